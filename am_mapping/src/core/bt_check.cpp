#include "am_mapping/bt_check.h"

#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace am_mapping {
namespace {

constexpr int kTreeDepth = 16;

/// Walks the inner node whose record is at data[*pos] (depth `depth`), counting it and its
/// descendants; false when the bits need bytes the file does not have or levels the tree
/// cannot have.
bool walk(const std::vector<char>& data, std::size_t* pos, int depth, std::size_t* nodes) {
  if (*pos + 2 > data.size() || depth > kTreeDepth) return false;
  const uint16_t bits = static_cast<uint8_t>(data[*pos]) | (static_cast<uint8_t>(data[*pos + 1]) << 8);
  *pos += 2;
  ++*nodes;
  for (int child = 0; child < 8; ++child) {
    const int b = (bits >> (2 * child)) & 3;  // 01 / 10: a leaf, 11: an inner node whose record follows
    if (b == 3) {
      if (!walk(data, pos, depth + 1, nodes)) return false;
    } else if (b != 0) {
      ++*nodes;
    }
  }
  return true;
}

}  // namespace

std::string checkBtFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open '" + path + "'";
  return checkBtStream(in, "'" + path + "'");
}

std::string checkBtStream(std::istream& in, const std::string& what) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("# Octomap OcTree binary file", 0) != 0)
    return what + " is not an OctoMap binary file (first line)";
  std::string id;
  long long size = -1;
  double res = 0.0;
  bool data = false;
  while (!data && std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "id") words >> id;
    else if (key == "size") words >> size;
    else if (key == "res") words >> res;
    else if (key == "data") data = true;
    else return what + ": unknown header keyword '" + key + "'";
  }
  if (!data || id != "OcTree" || size < 0 || !(res > 0.0))
    return what + ": incomplete header (need id OcTree, size >= 0, res > 0, data)";
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (size == 0) return "";
  std::size_t pos = 0, nodes = 0;
  if (!walk(bytes, &pos, 0, &nodes))
    return what + ": the node data is truncated or deeper than 16 levels";
  if (static_cast<long long>(nodes) != size)
    return what + ": " + std::to_string(nodes) + " nodes, the header says " + std::to_string(size);
  return "";
}

}  // namespace am_mapping
