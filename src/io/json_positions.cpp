// A second, small pass over a scene's JSON text that records positions. The
// parser's callback knows the path of each value but not where it is, so the
// positions come from this scanner, which only needs to find where tokens
// start: the text has already been checked by the parser.
#include "io/json_positions.h"

#include <radiant/error.h>

#include <nlohmann/json.hpp>

#include <set>
#include <string_view>

namespace radiant {
namespace {

class PositionScanner {
 public:
  PositionScanner(const std::string& text, const std::string& file) : m_text(text), m_file(file) {}

  PositionMap run() {
    if (at("\xEF\xBB\xBF")) m_at = 3;  // a UTF-8 byte order mark, which the parser skips too
    skip_blanks();
    value("", here());
    return std::move(m_map);
  }

 private:
  char peek() const { return m_at < m_text.size() ? m_text[m_at] : '\0'; }
  FileLoc here() const { return {m_line, m_column}; }
  void advance() {
    if (m_at >= m_text.size()) return;
    if (m_text[m_at] == '\n') {
      ++m_line;
      m_column = 1;
    } else {
      ++m_column;
    }
    ++m_at;
  }
  bool at(const char* s) const { return m_text.compare(m_at, std::char_traits<char>::length(s), s) == 0; }

  // Whitespace and the comments the parser accepts.
  void skip_blanks() {
    for (;;) {
      const char c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else if (at("//")) {
        // The parser ends a line comment at a carriage return too.
        while (m_at < m_text.size() && peek() != '\n' && peek() != '\r') advance();
      } else if (at("/*")) {
        advance(), advance();
        while (m_at < m_text.size() && !at("*/")) advance();
        advance(), advance();
      } else {
        return;
      }
    }
  }

  // A string token as written, quotes and escapes included.
  std::string string_token() {
    const size_t start = m_at;
    advance();
    while (m_at < m_text.size() && peek() != '"') {
      if (peek() == '\\') advance();
      advance();
    }
    advance();
    return m_text.substr(start, m_at - start);
  }

  void value(const std::string& path, FileLoc loc) {
    m_map.emplace(path, loc);
    const char c = peek();
    if (c == '{') {
      object(path);
    } else if (c == '[') {
      array(path);
    } else if (c == '"') {
      string_token();
    } else {
      // A number, true, false or null.
      while (m_at < m_text.size() && std::string_view(",]} \t\r\n/").find(peek()) == std::string_view::npos) advance();
    }
  }

  void object(const std::string& path) {
    advance();  // {
    std::set<std::string> keys;
    for (skip_blanks(); peek() == '"';) {
      const FileLoc loc = here();
      const std::string key = nlohmann::json::parse(string_token()).get<std::string>();
      const std::string member = path.empty() ? key : path + "." + key;
      if (!keys.insert(key).second) {
        throw InputError(m_file + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.column) + ": " +
                         member + ": duplicate key");
      }
      skip_blanks();
      advance();  // :
      skip_blanks();
      value(member, loc);
      skip_blanks();
      if (peek() == ',') advance();
      skip_blanks();
    }
    advance();  // }
  }

  void array(const std::string& path) {
    advance();  // [
    skip_blanks();
    for (size_t i = 0; peek() != ']' && m_at < m_text.size(); ++i) {
      const size_t before = m_at;
      value(path + "[" + std::to_string(i) + "]", here());
      // The parser has accepted the text, so every element moves on; should
      // the two ever disagree, the positions end here rather than loop.
      if (m_at == before) break;
      skip_blanks();
      if (peek() == ',') advance();
      skip_blanks();
    }
    advance();  // ]
  }

  const std::string& m_text;
  const std::string& m_file;
  size_t m_at = 0;
  int m_line = 1, m_column = 1;
  PositionMap m_map;
};

}  // namespace

PositionMap locate_json_values(const std::string& text, const std::string& file) {
  return PositionScanner(text, file).run();
}

}  // namespace radiant
