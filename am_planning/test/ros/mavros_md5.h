// Test helpers: RFC 1321 MD5 and the genmsg canonical MD5 text of a .msg definition, so the
// MD5 sum of a ROS 1 message type can be recomputed from its .msg files in C++.
// genmsg rules (genmsg.gentools.compute_md5_text): comments dropped; constants first as
// "type name=value"; then fields in order, built-in types as "type name" (arrays keep
// their brackets), message types as "<md5 of that type> name"; lines joined by '\n'.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace am_test {

inline std::string md5Hex(const std::string& input) {
  static const uint32_t K[64] = {
      0xd76aa478, 0xe8c7b756, 0x242070db, 0xc1bdceee, 0xf57c0faf, 0x4787c62a, 0xa8304613, 0xfd469501,
      0x698098d8, 0x8b44f7af, 0xffff5bb1, 0x895cd7be, 0x6b901122, 0xfd987193, 0xa679438e, 0x49b40821,
      0xf61e2562, 0xc040b340, 0x265e5a51, 0xe9b6c7aa, 0xd62f105d, 0x02441453, 0xd8a1e681, 0xe7d3fbc8,
      0x21e1cde6, 0xc33707d6, 0xf4d50d87, 0x455a14ed, 0xa9e3e905, 0xfcefa3f8, 0x676f02d9, 0x8d2a4c8a,
      0xfffa3942, 0x8771f681, 0x6d9d6122, 0xfde5380c, 0xa4beea44, 0x4bdecfa9, 0xf6bb4b60, 0xbebfbc70,
      0x289b7ec6, 0xeaa127fa, 0xd4ef3085, 0x04881d05, 0xd9d4d039, 0xe6db99e5, 0x1fa27cf8, 0xc4ac5665,
      0xf4292244, 0x432aff97, 0xab9423a7, 0xfc93a039, 0x655b59c3, 0x8f0ccc92, 0xffeff47d, 0x85845dd1,
      0x6fa87e4f, 0xfe2ce6e0, 0xa3014314, 0x4e0811a1, 0xf7537e82, 0xbd3af235, 0x2ad7d2bb, 0xeb86d391};
  static const int S[64] = {7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22,
                            5, 9,  14, 20, 5, 9,  14, 20, 5, 9,  14, 20, 5, 9,  14, 20,
                            4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23,
                            6, 10, 15, 21, 6, 10, 15, 21, 6, 10, 15, 21, 6, 10, 15, 21};
  std::vector<uint8_t> msg(input.begin(), input.end());
  const uint64_t bit_len = static_cast<uint64_t>(msg.size()) * 8u;
  msg.push_back(0x80);
  while (msg.size() % 64 != 56) msg.push_back(0);
  for (int i = 0; i < 8; ++i) msg.push_back(static_cast<uint8_t>(bit_len >> (8 * i)));
  uint32_t h[4] = {0x67452301, 0xefcdab89, 0x98badcfe, 0x10325476};
  for (std::size_t off = 0; off < msg.size(); off += 64) {
    uint32_t w[16];
    for (int i = 0; i < 16; ++i)
      w[i] = static_cast<uint32_t>(msg[off + 4 * i]) | static_cast<uint32_t>(msg[off + 4 * i + 1]) << 8 |
             static_cast<uint32_t>(msg[off + 4 * i + 2]) << 16 | static_cast<uint32_t>(msg[off + 4 * i + 3]) << 24;
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3];
    for (int i = 0; i < 64; ++i) {
      uint32_t f;
      int g;
      if (i < 16) {
        f = (b & c) | (~b & d);
        g = i;
      } else if (i < 32) {
        f = (d & b) | (~d & c);
        g = (5 * i + 1) % 16;
      } else if (i < 48) {
        f = b ^ c ^ d;
        g = (3 * i + 5) % 16;
      } else {
        f = c ^ (b | ~d);
        g = (7 * i) % 16;
      }
      const uint32_t tmp = d;
      d = c;
      c = b;
      const uint32_t x = a + f + K[i] + w[g];
      b = b + ((x << S[i]) | (x >> (32 - S[i])));
      a = tmp;
    }
    h[0] += a;
    h[1] += b;
    h[2] += c;
    h[3] += d;
  }
  std::string hex;
  char buf[3];
  for (uint32_t v : h)
    for (int i = 0; i < 4; ++i) {
      std::snprintf(buf, sizeof(buf), "%02x", static_cast<unsigned>((v >> (8 * i)) & 0xffu));
      hex += buf;
    }
  return hex;
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Resolves "pkg/Type" to the text of its .msg file from a package -> msg directory map.
class MsgResolver {
 public:
  explicit MsgResolver(std::map<std::string, std::string> msg_dirs) : dirs_(std::move(msg_dirs)) {}

  std::string text(const std::string& full_type) const {
    const auto slash = full_type.find('/');
    const auto it = dirs_.find(full_type.substr(0, slash));
    if (slash == std::string::npos || it == dirs_.end()) throw std::runtime_error("unknown package of " + full_type);
    return readFile(it->second + "/" + full_type.substr(slash + 1) + ".msg");
  }

  /// genmsg canonical MD5 text of `full_type` ("pkg/Type").
  std::string md5Text(const std::string& full_type) const {
    static const std::set<std::string> builtins = {"bool",   "int8",    "uint8",   "int16",  "uint16",
                                                   "int32",  "uint32",  "int64",   "uint64", "float32",
                                                   "float64", "string", "time",    "duration", "char", "byte"};
    const std::string pkg = full_type.substr(0, full_type.find('/'));
    std::vector<std::string> constants, fields;
    std::istringstream lines(text(full_type));
    std::string line;
    while (std::getline(lines, line)) {
      const std::string first = trim(line.substr(0, line.find('#')));
      if (first.empty()) continue;
      const auto sp = first.find_first_of(" \t");
      const std::string type = first.substr(0, sp);
      const std::string rest = trim(first.substr(sp));
      const auto eq = rest.find('=');
      if (eq != std::string::npos) {
        // Constant. A string constant's value is the raw rest of the line (comments included).
        const std::string name = trim(rest.substr(0, eq));
        std::string value;
        if (type == "string") {
          value = trim(line.substr(line.find('=') + 1));
        } else {
          value = trim(rest.substr(eq + 1));
        }
        constants.push_back(type + " " + name + "=" + value);
        continue;
      }
      const std::string base = type.substr(0, type.find('['));
      if (builtins.count(base)) {
        fields.push_back(type + " " + rest);
      } else {
        std::string dep = base;
        if (dep == "Header") dep = "std_msgs/Header";
        else if (dep.find('/') == std::string::npos) dep = pkg + "/" + dep;
        fields.push_back(md5(dep) + " " + rest);
      }
    }
    std::string out;
    for (const auto& c : constants) out += c + "\n";
    for (const auto& f : fields) out += f + "\n";
    if (!out.empty()) out.pop_back();
    return out;
  }

  std::string md5(const std::string& full_type) const { return md5Hex(md5Text(full_type)); }

 private:
  std::map<std::string, std::string> dirs_;
};

}  // namespace am_test
