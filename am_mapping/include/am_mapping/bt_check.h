// A structural check of an OctoMap binary (.bt) file before octomap reads it: octomap's
// reader trusts the node bits and keeps expanding past the end of a truncated or corrupted
// file, which exhausts memory (found by am_fuzz_readers). ROS-free; std only.
#pragma once

#include <istream>
#include <string>

namespace am_mapping {

/// Empty when `path` holds a complete OcTree binary: the header (first line
/// "# Octomap OcTree binary file", "id OcTree", "size N", "res R > 0", "data"), then one
/// 2-byte record per inner node in pre-order whose child bits never go deeper than 16 levels
/// nor need more bytes than the file has, N nodes (inner + leaves) in all. Else the reason.
std::string checkBtFile(const std::string& path);
/// The same check of OctoMap binary data read from `in` (e.g. a map snapshot's bytes); `what`
/// names the source in the reason.
std::string checkBtStream(std::istream& in, const std::string& what);

}  // namespace am_mapping
