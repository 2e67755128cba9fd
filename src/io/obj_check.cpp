#include "io/obj_check.h"

#include "io/file_bytes.h"

#include <radiant/error.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <string_view>
#include <vector>

namespace radiant {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The whitespace-separated tokens of a line, up to a '#' comment.
void split(std::string_view line, std::vector<std::string_view>* tokens) {
  tokens->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size() || line[i] == '#') break;
    const size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    tokens->push_back(line.substr(start, i - start));
  }
}

// A token quoted for a message, cut short when long.
std::string shown(std::string_view token) {
  std::string s(token.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + s + (token.size() > 40 ? "...'" : "'");
}

// Where a problem is: "<where>: <file>: line <N>: <keyword>: ".
class Place {
 public:
  Place(const std::string& where, const std::string& file) : m_prefix(where + ": " + file + ": line ") {}
  [[noreturn]] void fail(size_t line, std::string_view keyword, const std::string& message) const {
    throw InputError(m_prefix + std::to_string(line) + ": " + std::string(keyword) + ": " + message);
  }

 private:
  std::string m_prefix;
};

// A finite number within float range, or an error naming the token.
double parse_number(std::string_view token, const Place& place, size_t line, std::string_view keyword) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars takes no '+'
  double value = 0.0;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range && stop == end) {
    // Beyond double range: an overflow unless it is a tiny number (-> 0).
    value = std::strtod(std::string(token).c_str(), nullptr);
    if (std::abs(value) <= 1.0) return 0.0;
    place.fail(line, keyword, std::string(token) + " overflows a float");
  }
  if (ec != std::errc() || stop != end) place.fail(line, keyword, shown(token) + " is not a number");
  if (!std::isfinite(value)) place.fail(line, keyword, shown(token) + " is not a finite number");
  if (std::abs(value) > double(std::numeric_limits<float>::max())) {
    place.fail(line, keyword, std::string(token) + " overflows a float");
  }
  return value;
}

// The numbers after the keyword; their count must lie in [lo, hi].
void expect_numbers(const std::vector<std::string_view>& tokens, size_t lo, size_t hi, const char* expected,
                    const Place& place, size_t line, double* out = nullptr) {
  const size_t n = tokens.size() - 1;
  if (n < lo || n > hi) {
    place.fail(line, tokens[0], std::string("expected ") + expected + ", got " + std::to_string(n) + " value" +
                                    (n == 1 ? "" : "s"));
  }
  for (size_t i = 1; i < tokens.size(); ++i) {
    const double v = parse_number(tokens[i], place, line, tokens[0]);
    if (out) out[i - 1] = v;
  }
}

// Counts of the elements faces refer to, and the references beyond the
// count seen so far (legal only if the file defines them later).
struct Element {
  const char* name;  // "vertex", "normal", "texture coordinate"
  const char* plural;
  int64_t count = 0;
  struct Forward {
    size_t line;
    int64_t index;
  };
  std::vector<Forward> forward;
};

// One index at s[i] ("7", "-1"), checked against `e`; advances i past it.
// Returns false when there are no digits there.
bool check_index(std::string_view s, size_t& i, Element& e, const Place& place, size_t line) {
  bool negative = false;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) negative = s[i++] == '-';
  const size_t first = i;
  int64_t value = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
    value = value * 10 + (s[i++] - '0');
    if (value > std::numeric_limits<int>::max()) {
      while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
      place.fail(line, "f", std::string(e.name) + " index " + std::string(s.substr(first, i - first)) + " out of range");
    }
  }
  if (i == first) return false;
  if (value == 0) place.fail(line, "f", std::string(e.name) + " index 0 (indices start at 1)");
  if (negative) {
    // Relative to the elements defined so far.
    if (value > e.count) {
      place.fail(line, "f", std::string(e.name) + " index -" + std::to_string(value) + " out of range (" +
                                std::to_string(e.count) + " " + e.plural + " before this line)");
    }
  } else if (value > e.count) {
    e.forward.push_back({line, value});
  }
  return true;
}

// The vertex references after "f": "v", "v/t", "v//n" or "v/t/n" each.
// Returns how many there are.
size_t check_face(std::string_view s, Element& v, Element& vt, Element& vn, const Place& place, size_t line) {
  size_t i = 0, refs = 0;
  for (;;) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i == s.size() || s[i] == '#') return refs;
    const size_t start = i;
    bool ok = check_index(s, i, v, place, line);
    if (ok && i < s.size() && s[i] == '/') {
      ++i;
      if (i < s.size() && s[i] == '/') {
        ++i;
        ok = check_index(s, i, vn, place, line);  // v//n
      } else {
        ok = check_index(s, i, vt, place, line);  // v/t or v/t/n
        if (ok && i < s.size() && s[i] == '/') ok = check_index(s, ++i, vn, place, line);
      }
    }
    if (!ok || (i < s.size() && !is_space(s[i]) && s[i] != '#')) {
      size_t stop = start;
      while (stop < s.size() && !is_space(s[stop])) ++stop;
      place.fail(line, "f", "malformed vertex reference " + shown(s.substr(start, stop - start)));
    }
    ++refs;
  }
}

// The file names after "mtllib", split at spaces ("\ " escapes one), as
// tinyobjloader reads them.
std::vector<std::string> mtllib_names(std::string_view rest) {
  std::vector<std::string> names;
  std::string current;
  for (size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] == '\\' && i + 1 < rest.size()) {
      current += rest[++i];
    } else if (rest[i] == ' ') {
      if (!current.empty()) names.push_back(current);
      current.clear();
    } else {
      current += rest[i];
    }
  }
  if (!current.empty()) names.push_back(current);
  return names;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Checks one MTL file and adds the names of its materials to `names`.
void check_mtl_file(const std::string& path, const std::string& where, std::set<std::string>* names) {
  const FileBytes bytes(path, where);
  TextLines reader(bytes.view());
  const Place place(where, path);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (reader.next(&line)) {
    split(line, &tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    const size_t at = reader.number();
    if (key == "newmtl") {
      // tinyobjloader's name: the rest of the line.
      const std::string_view name = trim(trim(line).substr(6));
      if (name.empty()) place.fail(at, key, "missing material name");
      names->insert(std::string(name));
    } else if (key == "Ka" || key == "Kd" || key == "Ks" || key == "Ke" || key == "Kt" || key == "Tf") {
      double c[3];
      expect_numbers(tokens, 3, 3, "3 numbers (r g b)", place, at, c);
      for (int i = 0; i < 3; ++i) {
        if (c[i] < 0.0) place.fail(at, key, "components must not be negative, got " + std::string(tokens[i + 1]));
      }
    } else if (key == "Ns") {
      double ns;
      expect_numbers(tokens, 1, 1, "1 number", place, at, &ns);
      if (ns < 0.0) place.fail(at, key, "the exponent must not be negative, got " + std::string(tokens[1]));
    } else if (key == "Ni" || key == "d" || key == "Tr") {
      expect_numbers(tokens, 1, 1, "1 number", place, at);
    }
  }
}

// tinyobjloader's path for an mtllib name: the OBJ's directory joined with
// the name as written.
std::string mtl_path(const std::filesystem::path& obj, const std::string& name) {
  const std::string dir = obj.parent_path().string();
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace

std::vector<std::filesystem::path> check_obj(std::string_view text, const std::filesystem::path& obj,
                                             const std::string& where) {
  const std::string file = obj.string();
  TextLines reader(text);
  std::vector<std::filesystem::path> mtl_files;
  const Place place(where, file);
  Element v{"vertex", "vertices", 0, {}}, vt{"texture coordinate", "texture coordinates", 0, {}}, vn{"normal", "normals", 0, {}};
  std::set<std::string> material_names;
  bool any_mtl = false;
  struct Use {
    size_t line;
    std::string name;
  };
  std::vector<Use> uses;  // the first line of each usemtl name
  std::set<std::string> used;

  std::string_view line;
  std::vector<std::string_view> tokens;
  while (reader.next(&line)) {
    const size_t at = reader.number();
    // Faces, the most common statement, are read in one pass.
    size_t k = 0;
    while (k < line.size() && is_space(line[k])) ++k;
    if (k + 1 < line.size() && line[k] == 'f' && is_space(line[k + 1])) {
      const size_t refs = check_face(line.substr(k + 1), v, vt, vn, place, at);
      if (refs < 3) place.fail(at, "f", "a face needs at least 3 vertices, got " + std::to_string(refs));
      continue;
    }
    split(line, &tokens);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      // x y z, optionally w or a vertex colour r g b.
      expect_numbers(tokens, 3, 7, "x y z", place, at);
      ++v.count;
    } else if (key == "vn") {
      expect_numbers(tokens, 3, 3, "x y z", place, at);
      ++vn.count;
    } else if (key == "vt") {
      expect_numbers(tokens, 1, 3, "u [v [w]]", place, at);
      ++vt.count;
    } else if (key == "f") {
      place.fail(at, key, "a face needs at least 3 vertices, got 0");
    } else if (key == "mtllib") {
      const std::string_view rest = trim(trim(line).substr(6));
      bool found = false;
      std::string tried;
      for (const std::string& name : mtllib_names(rest)) {
        const std::string path = mtl_path(obj, name);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) {
          tried += (tried.empty() ? "" : ", ") + path;
          continue;
        }
        // tinyobjloader reads the first one it finds.
        check_mtl_file(path, where, &material_names);
        if (std::find(mtl_files.begin(), mtl_files.end(), std::filesystem::path(path)) == mtl_files.end())
          mtl_files.emplace_back(path);
        found = any_mtl = true;
        break;
      }
      if (!found) {
        place.fail(at, key, rest.empty() ? "missing file name" : "MTL file not found: " + tried);
      }
    } else if (key == "usemtl") {
      if (tokens.size() < 2) place.fail(at, key, "missing material name");
      const std::string name(tokens[1]);
      if (used.insert(name).second) uses.push_back({at, name});
    }
  }
  // Forward references, now that every element is counted.
  for (const Element* e : {&v, &vt, &vn}) {
    for (const Element::Forward& f : e->forward) {
      if (f.index > e->count) {
        place.fail(f.line, "f", std::string(e->name) + " index " + std::to_string(f.index) + " out of range (" +
                                    std::to_string(e->count) + " " + e->plural + ")");
      }
    }
  }
  if (any_mtl) {
    for (const Use& u : uses) {
      if (!material_names.count(u.name)) place.fail(u.line, "usemtl", "no material " + shown(u.name) + " in the MTL");
    }
  }
  return mtl_files;
}

std::vector<std::filesystem::path> mtl_files_of(const std::filesystem::path& obj) {
  std::vector<std::filesystem::path> files;
  std::ifstream in(obj);
  std::string line;
  while (std::getline(in, line)) {
    const std::string_view t = trim(line);
    if (t.rfind("mtllib", 0) != 0 || (t.size() > 6 && !is_space(t[6]))) continue;
    for (const std::string& name : mtllib_names(trim(t.substr(6)))) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(mtl_path(obj, name), ec)) continue;
      files.emplace_back(mtl_path(obj, name));
      break;
    }
  }
  return files;
}

}  // namespace radiant
