// SPDX-License-Identifier: MIT
// Files small enough to read in one sitting (issue 21, "Simple to read and to change"): no
// source file of src/ over kMaxFileLines lines and no function over kMaxFunctionLines, each
// but for the files and functions of the exception lists below, which say why. An
// exception that no longer applies fails too, so that the lists only shrink.
//
// Functions are found without a parser, by brace matching on the code of this project's
// style: comments, string and character literals (raw strings too) and preprocessor lines
// are blanked first; then every brace at namespace or class level opens a namespace, a
// class (struct, union, enum), a function body or an initialiser, told apart by the text
// since the previous ';', '{' or '}' at that level. A function's lines run from the first
// line of its declaration to its closing brace. Lambdas and local classes are part of the
// function they are in; a lambda initialising a variable at namespace level counts as a
// function of that name.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "support/maps.h"
#include "support/run.h"

namespace t_cli_source_size_test {

namespace fs = std::filesystem;
namespace t = shbake::test;

namespace {

constexpr int kMaxFileLines = 500;
constexpr int kMaxFunctionLines = 80;

// Files of src/ (relative paths) still over kMaxFileLines.
const std::map<std::string, std::string>& file_exceptions() {
  static const std::map<std::string, std::string> table{};
  return table;
}

// Functions still over kMaxFunctionLines, as "FILE:NAME".
const std::map<std::string, std::string>& function_exceptions() {
  static const std::map<std::string, std::string> table{};
  return table;
}

bool is_ident(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

int line_count(std::string_view text) {
  const auto newlines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  return newlines + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

// `text` with comments, string and character literals and preprocessor lines replaced by
// spaces, every newline kept.
std::string code_only(std::string_view text) {
  std::string out(text);
  const std::size_t n = text.size();
  const auto blank = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to && k < n; ++k) {
      if (out[k] != '\n') out[k] = ' ';
    }
  };
  // Past the quote that closes the literal opened at `open`.
  const auto quoted_end = [&](std::size_t open, char quote) {
    std::size_t k = open + 1;
    while (k < n && text[k] != quote && text[k] != '\n') k += text[k] == '\\' ? 2 : 1;
    return std::min(k + 1, n);
  };
  const auto raw_prefix = [&](std::size_t i) {  // R" of a raw string, also u8R", LR", ...
    if (i == 0 || !is_ident(text[i - 1])) return true;
    const char p = text[i - 1];
    return (p == '8' || p == 'u' || p == 'U' || p == 'L') && (i < 2 || !is_ident(text[i - 2]) || p == '8');
  };
  bool line_start = true;
  std::size_t i = 0;
  while (i < n) {
    const char c = text[i];
    const char next = i + 1 < n ? text[i + 1] : '\0';
    if (c == '\n') {
      line_start = true;
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // a preprocessor line and its continuations
      std::size_t k = i;
      while (k < n && !(text[k] == '\n' && text[k - 1] != '\\')) ++k;
      blank(i, k);
      i = k;
      continue;
    }
    if (c != ' ' && c != '\t') line_start = false;
    std::size_t end = i + 1;
    if (c == '/' && next == '/') {
      end = std::min(text.find('\n', i), n);
      blank(i, end);
    } else if (c == '/' && next == '*') {
      const std::size_t k = text.find("*/", i + 2);
      end = k == std::string_view::npos ? n : k + 2;
      blank(i, end);
    } else if (c == 'R' && next == '"' && raw_prefix(i)) {
      const std::size_t paren = text.find('(', i + 2);
      const std::string close = paren == std::string_view::npos
                                    ? std::string()
                                    : ")" + std::string(text.substr(i + 2, paren - (i + 2))) + "\"";
      const std::size_t k = close.empty() ? std::string_view::npos : text.find(close, paren);
      end = k == std::string_view::npos ? n : k + close.size();
      blank(i + 1, end);
    } else if (c == '"') {
      end = quoted_end(i, '"');
      blank(i + 1, end - 1);
    } else if (c == '\'') {
      // A digit separator (1'000'000) is inside a number; a character literal is not.
      std::size_t k = i;
      while (k > 0 && (is_ident(text[k - 1]) || text[k - 1] == '\'' || text[k - 1] == '.')) --k;
      if (k == i || std::isdigit(static_cast<unsigned char>(text[k])) == 0) {
        end = quoted_end(i, '\'');
        blank(i + 1, end - 1);
      }
    }
    i = end;
  }
  return out;
}

struct FunctionSpan {
  std::string name;
  int first_line = 0;  // 1-based
  int last_line = 0;
  int lines() const { return last_line - first_line + 1; }
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())) != 0) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())) != 0) s.remove_suffix(1);
  return s;
}

bool starts_with_word(std::string_view s, std::string_view word) {
  return s.starts_with(word) && (s.size() == word.size() || !is_ident(s[word.size()]));
}

// The head without what cannot make it a function or a class: attributes and
// "template <...>".
std::string_view bare_head(std::string_view head) {
  for (bool again = true; again;) {
    again = false;
    head = trim(head);
    if (head.starts_with("[[") && head.find("]]") != std::string_view::npos) {
      head = head.substr(head.find("]]") + 2);
      again = true;
    }
    if (starts_with_word(head, "template") && head.find('<') != std::string_view::npos) {
      int depth = 0;
      for (std::size_t k = head.find('<'); k < head.size(); ++k) {
        depth += head[k] == '<' ? 1 : head[k] == '>' ? -1 : 0;
        if (depth == 0) {
          head = head.substr(k + 1);
          again = true;
          break;
        }
      }
    }
  }
  return head;
}

std::size_t matching_brace(std::string_view code, std::size_t open) {
  int depth = 0;
  for (std::size_t k = open; k < code.size(); ++k) {
    if (code[k] == '{') ++depth;
    if (code[k] == '}' && --depth == 0) return k;
  }
  return code.size() - 1;
}

// A head "X(...) : a_(1), b_" before "{": the brace initialises a member of a constructor's
// initialiser list (the body's brace follows ")" or "}").
bool member_initialiser(std::string_view head) {
  const std::string_view h = trim(head);
  if (h.empty() || !(is_ident(h.back()) || h.back() == '>')) return false;
  std::size_t k = h.find('(');
  for (int depth = 0; k < h.size(); ++k) {
    depth += h[k] == '(' ? 1 : h[k] == ')' ? -1 : 0;
    if (depth == 0) break;
  }
  for (++k; k < h.size(); ++k) {
    if (h[k] == ':' && h[k - 1] != ':' && (k + 1 == h.size() || h[k + 1] != ':')) return true;
  }
  return false;
}

// The start of a name ending at `end` of `s` ("A::f", "~A").
std::size_t name_start(std::string_view s, std::size_t end) {
  while (end > 0 && (is_ident(s[end - 1]) || s[end - 1] == ':' || s[end - 1] == '~')) --end;
  return end;
}

// "A::f" of "int A::f(int x) const", "g" of "const auto g = [](int) ...", "operator()".
std::string function_name(std::string_view head) {
  std::size_t paren = head.find('(');
  if (const std::size_t op = head.find("operator"); op < paren) {
    if (head.substr(paren).starts_with("()")) paren = head.find('(', paren + 2);
    const std::size_t k = name_start(head, op);
    return std::string(trim(head.substr(k, paren - k)));
  }
  std::string_view before = trim(head.substr(0, paren));
  if (!before.empty() && before.back() == ']') {  // a lambda: the variable it initialises
    const std::size_t eq = before.rfind('=');
    before = trim(before.substr(0, eq == std::string_view::npos ? 0 : eq));
  }
  return std::string(before.substr(name_start(before, before.size())));
}

// `head` without leading access specifiers ("public:").
std::string_view without_access(std::string_view head) {
  for (bool again = true; again;) {
    again = false;
    head = trim(head);
    for (std::string_view access : {"public", "private", "protected"}) {
      if (starts_with_word(head, access) && trim(head.substr(access.size())).starts_with(':')) {
        head = head.substr(head.find(':') + 1);
        again = true;
      }
    }
  }
  return head;
}

std::vector<FunctionSpan> functions_of(std::string_view text) {
  const std::string code = code_only(text);
  std::vector<int> line_of(code.size() + 1, 1);
  for (std::size_t k = 0; k < code.size(); ++k) line_of[k + 1] = line_of[k] + (code[k] == '\n' ? 1 : 0);
  std::vector<FunctionSpan> out;
  std::size_t head_start = 0;
  for (std::size_t i = 0; i < code.size(); ++i) {
    if (code[i] == ';' || code[i] == '}') {
      head_start = i + 1;
      continue;
    }
    if (code[i] != '{') continue;
    // The declaration from its first line (a template header or attribute included); the
    // head as it tells what the brace opens.
    const std::string_view decl = without_access(std::string_view(code).substr(head_start, i - head_start));
    const std::string_view head = bare_head(decl);
    const bool scope = starts_with_word(head, "namespace") || starts_with_word(head, "extern") ||
                       (starts_with_word(head, "inline") && starts_with_word(trim(head.substr(6)), "namespace"));
    const bool type = starts_with_word(head, "class") || starts_with_word(head, "struct") ||
                      starts_with_word(head, "union") || starts_with_word(head, "enum") ||
                      starts_with_word(head, "typedef");
    if (scope || type) {  // its contents are read at their own level
      head_start = i + 1;
      continue;
    }
    const std::size_t close = matching_brace(code, i);
    const bool in_parentheses = std::count(head.begin(), head.end(), '(') > std::count(head.begin(), head.end(), ')');
    if (head.find('(') == std::string_view::npos || in_parentheses || member_initialiser(head)) {
      i = close;  // an initialiser: the statement goes on to its ';'
      continue;
    }
    const auto first = static_cast<std::size_t>(decl.data() - code.data());
    out.push_back({function_name(head), line_of[first], line_of[close]});
    i = close;
    head_start = close + 1;
  }
  return out;
}

// Each .cpp, .h and .inc file of src/, by its path relative to src/.
std::map<std::string, std::string> source_texts() {
  std::map<std::string, std::string> out;
  const fs::path src = fs::path(t::source_dir()) / "src";
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".cpp" && ext != ".h" && ext != ".inc")) continue;
    out[fs::relative(e.path(), src).generic_string()] = t::read_bytes(e.path().string());
  }
  return out;
}

// The function spans of `text` over kMaxFunctionLines, as "NAME (N lines from line L)".
std::vector<std::string> long_functions(std::string_view text) {
  std::vector<std::string> out;
  for (const FunctionSpan& f : functions_of(text)) {
    if (f.lines() > kMaxFunctionLines) {
      out.push_back(f.name + " (" + std::to_string(f.lines()) + " lines from line " + std::to_string(f.first_line) + ")");
    }
  }
  return out;
}

// "NAME:FIRST-LAST" of each function of `text`.
std::vector<std::string> spans_of(std::string_view text) {
  std::vector<std::string> out;
  for (const FunctionSpan& f : functions_of(text)) {
    out.push_back(f.name + ":" + std::to_string(f.first_line) + "-" + std::to_string(f.last_line));
  }
  return out;
}

std::string lines_of_text(int n, const std::string& line) {
  std::string s;
  for (int i = 0; i < n; ++i) s += line + "\n";
  return s;
}

}  // namespace

TEST_CASE("no source file of src/ is over 500 lines but the listed exceptions", "[cli][source-size]") {
  const auto texts = source_texts();
  REQUIRE(texts.size() > 200);  // the source tree is scanned, not an empty folder
  std::vector<std::string> over;
  for (const auto& [path, text] : texts) {
    const int lines = line_count(text);
    const bool excepted = file_exceptions().contains(path);
    if (lines > kMaxFileLines && !excepted) over.push_back(path + ": " + std::to_string(lines) + " lines");
    if (excepted && lines <= kMaxFileLines) {
      over.push_back(path + ": " + std::to_string(lines) + " lines, no longer an exception: remove it from the list");
    }
  }
  for (const auto& [path, why] : file_exceptions()) {
    if (!texts.contains(path)) over.push_back(path + ": listed as an exception but gone: remove it from the list");
  }
  std::string report;
  for (const std::string& o : over) report += "\n  " + o;
  INFO("files over " << kMaxFileLines << " lines (split each into files of one role):" << report);
  CHECK(over.empty());
}

TEST_CASE("no function of src/ is over 80 lines but the listed exceptions", "[cli][source-size]") {
  std::vector<std::string> over;
  std::set<std::string> seen;
  int functions = 0;
  for (const auto& [path, text] : source_texts()) {
    for (const FunctionSpan& f : functions_of(text)) {
      ++functions;
      const std::string key = path + ":" + f.name;
      const bool excepted = function_exceptions().contains(key);
      if (excepted) seen.insert(key);
      if (f.lines() > kMaxFunctionLines && !excepted) {
        over.push_back(key + ": " + std::to_string(f.lines()) + " lines from line " + std::to_string(f.first_line));
      }
      if (excepted && f.lines() <= kMaxFunctionLines) {
        over.push_back(key + ": " + std::to_string(f.lines()) + " lines, no longer an exception: remove it from the list");
      }
    }
  }
  for (const auto& [key, why] : function_exceptions()) {
    if (!seen.contains(key)) over.push_back(key + ": listed as an exception but gone: remove it from the list");
  }
  // The functions are found, not a handful: src/ defines over a thousand.
  CHECK(functions > 1000);
  std::string report;
  for (const std::string& o : over) report += "\n  " + o;
  INFO("functions over " << kMaxFunctionLines << " lines (cut each into named steps):" << report);
  CHECK(over.empty());
}

TEST_CASE("the size checks flag an over-long text and see through literals and comments", "[cli][source-size]") {
  SECTION("file lines are counted as wc -l does, a last line without a newline included") {
    CHECK(line_count("") == 0);
    CHECK(line_count("a\nb\n") == 2);
    CHECK(line_count("a\nb") == 2);
    CHECK(line_count(lines_of_text(501, "x;")) == 501);
  }
  SECTION("a function of 81 lines is flagged, one of 80 is not") {
    const std::string f81 = "int f(int x) {\n" + lines_of_text(79, "  ++x;") + "}\n";
    const std::string f80 = "int g(int x) {\n" + lines_of_text(78, "  ++x;") + "}\n";
    CHECK(long_functions(f81) == std::vector<std::string>{"f (81 lines from line 1)"});
    CHECK(long_functions(f80).empty());
    // The declaration's first line counts: a signature over two lines makes 81.
    CHECK(long_functions("int g(int x,\n      int y) {\n" + lines_of_text(78, "  ++x;") + "}\n") ==
          std::vector<std::string>{"g (81 lines from line 1)"});
  }
  SECTION("namespaces, classes and member functions, each function on its own") {
    const std::string text =
        "namespace a::b {\nnamespace {\n"
        "struct S {\n public:\n  S(int v) : v_(v), w_{v} {}\n  int get() const noexcept { return v_; }\n"
        "  int v_;\n  int w_{0};\n};\n}  // namespace\n"
        "template <class T>\nT S2::twice(T x) const {\n  return x + x;\n}\n"
        "const auto add = [](int p, int q) {\n  return p + q;\n};\n"
        "std::string h(std::vector<int> v = {}) {\n  if (v.empty()) {\n    return \"}\";\n  }\n  return {};\n}\n"
        "}  // namespace a::b\n";
    const std::vector<std::string> found = spans_of(text);
    CHECK(found == std::vector<std::string>{"S:5-5", "get:6-6", "S2::twice:11-14", "add:15-17", "h:18-23"});
  }
  SECTION("braces in comments, strings, characters, raw strings and preprocessor lines are not code") {
    const std::string text =
        "// {\n/* } { */\nint f() {\n  const char* s = \"{ \\\" {\";\n  char c = '{';\n  char q = '\\'';\n"
        "  const char* r = R\"x(} \" {)x\";\n#define OPEN {\n  int n = 1'000'000;\n  return n;\n}\n"
        "int g() {\n  return 0;\n}\n";
    const std::vector<std::string> found = spans_of(text);
    CHECK(found == std::vector<std::string>{"f:3-11", "g:12-14"});
    CHECK(code_only("a /* b */ c").size() == 11);
  }
  SECTION("an initialiser at namespace level is not a function") {
    const std::string text = "const std::map<int, int> table{\n" + lines_of_text(90, "  {1, 2},") + "};\n" +
                             "int k() { return 1; }\n";
    const auto found = functions_of(text);
    REQUIRE(found.size() == 1);
    CHECK(found.front().name == "k");
  }
}

}  // namespace t_cli_source_size_test
