// SPDX-License-Identifier: MIT
// The documents stay usable from a clone: every relative link in README.md and in the
// Markdown files of docs/, formats/, data/ and examples/ names a file or folder of the
// repository, and every #anchor a heading or an <a id> of the file it points into;
// README.md stays a short guide (at most 200 lines); and nothing that ships (src, docs,
// README.md, formats, man) cites research/, a folder outside this repository.
#include <catch2/catch.hpp>

#include <cctype>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/maps.h"
#include "support/run.h"

namespace t_cli_doc_links_test {

namespace fs = std::filesystem;
namespace t = shbake::test;

namespace {

constexpr std::size_t kReadmeMaxLines = 200;

std::vector<fs::path> markdown_files() {
  const fs::path root = t::source_dir();
  std::vector<fs::path> files{root / "README.md"};
  for (const char* dir : {"docs", "formats", "data", "examples"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      if (e.is_regular_file() && e.path().extension() == ".md") files.push_back(e.path());
    }
  }
  return files;
}

// The lines of `text` outside fenced code blocks, where '#' starts no heading.
std::string without_fences(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  bool fenced = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (!fenced) out += line + "\n";
  }
  return out;
}

// The text without code blocks and inline code spans, where brackets are not links.
std::string prose(const std::string& text) {
  return std::regex_replace(without_fences(text), std::regex("`[^`\n]*`"), "");
}

// GitHub's anchor for a heading: lower case, punctuation other than '-' and '_' dropped,
// spaces turned into '-'; bytes of non-ASCII letters are kept.
std::string slug(const std::string& heading) {
  std::string s;
  for (unsigned char c : heading) {
    if (c >= 0x80 || std::isalnum(c) || c == '-' || c == '_') {
      s += static_cast<char>(std::tolower(c));
    } else if (c == ' ') {
      s += '-';
    }
  }
  return s;
}

// Every anchor a link may name in `file`: heading slugs (repeats numbered -1, -2, ... as
// GitHub does) and explicit <a id="..."> or <a name="...">.
std::set<std::string> anchors(const fs::path& file) {
  const std::string text = without_fences(t::read_bytes(file.string()));
  std::set<std::string> found;
  std::istringstream in(text);
  std::string line;
  const std::regex heading("^#{1,6}\\s+(.*?)\\s*#*\\s*$");
  while (std::getline(in, line)) {
    std::smatch m;
    if (!std::regex_match(line, m, heading)) continue;
    const std::string base = slug(m[1].str());
    std::string name = base;
    for (int k = 1; found.count(name) != 0; ++k) name = base + "-" + std::to_string(k);
    found.insert(name);
  }
  const std::string raw = t::read_bytes(file.string());
  const std::regex explicit_id("<a\\s+(?:id|name)=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(raw.begin(), raw.end(), explicit_id); it != std::sregex_iterator(); ++it) {
    found.insert((*it)[1].str());
  }
  return found;
}

using AnchorCache = std::map<fs::path, std::set<std::string>>;

// Why the relative link `target` in `file` does not resolve, or empty when it does.
// `cache` keeps the anchors of the files read so far.
std::string broken(const fs::path& file, const std::string& target, AnchorCache& cache) {
  const fs::path root = fs::weakly_canonical(t::source_dir());
  const auto hash = target.find('#');
  const std::string path_part = target.substr(0, hash);
  const fs::path to = fs::weakly_canonical(path_part.empty() ? file : file.parent_path() / path_part);
  const std::string rel = to.lexically_relative(root).generic_string();
  if (rel.empty() || rel.rfind("..", 0) == 0) return "points outside the repository";
  if (!fs::exists(to)) return "names no file";
  if (hash == std::string::npos) return "";
  const std::string anchor = target.substr(hash + 1);
  if (to.extension() != ".md") return "has an anchor into a file that is not Markdown";
  if (cache.count(to) == 0) cache[to] = anchors(to);
  return cache[to].count(anchor) != 0 ? "" : "names no heading of " + rel;
}

}  // namespace

TEST_CASE("every relative link in the docs resolves to a file and heading of the repository", "[cli][docs]") {
  const std::regex link("!?\\[[^\\]]*\\]\\(([^)\\s]+)(?:\\s+\"[^\"]*\")?\\)");
  AnchorCache cache;
  int checked = 0;
  for (const fs::path& file : markdown_files()) {
    const std::string text = prose(t::read_bytes(file.string()));
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
      std::string target = (*it)[1].str();
      if (target.front() == '<' && target.back() == '>') target = target.substr(1, target.size() - 2);
      if (std::regex_search(target, std::regex("^[a-z][a-z0-9+.-]*:"))) continue;  // https:, mailto:
      INFO(fs::path(file).lexically_relative(t::source_dir()).generic_string() << ": (" << target << ")");
      CHECK(broken(file, target, cache) == "");
      ++checked;
    }
  }
  CHECK(checked > 50);  // the docs link to each other a great deal; none found means a bad pattern
}

TEST_CASE("the link checker finds broken links and anchors", "[cli][docs]") {
  const fs::path readme = fs::path(t::source_dir()) / "README.md";
  const fs::path guide = fs::path(t::source_dir()) / "docs" / "guide.md";
  AnchorCache cache;
  CHECK(broken(readme, "docs/guide.md", cache) == "");
  CHECK(broken(readme, "formats/", cache) == "");
  CHECK(broken(readme, "docs/no-such-file.md", cache) == "names no file");
  CHECK(broken(readme, "../shared/hdri/README.md", cache) == "points outside the repository");
  CHECK(broken(guide, "hacking.md#tests", cache) == "");             // a heading
  CHECK(broken(guide, "hacking.md#add-target", cache) == "");        // an <a id>
  CHECK(broken(guide, "#no-such-heading", cache).rfind("names no heading", 0) == 0);
  CHECK(broken(guide, "../LICENSE#x", cache) == "has an anchor into a file that is not Markdown");
  CHECK(slug("4. Irradiance, `--target` and E/pi") == "4-irradiance---target-and-epi");
}

TEST_CASE("README.md is a short guide", "[cli][docs]") {
  const std::string readme = t::read_bytes(t::source_dir() + "/README.md");
  std::size_t lines = 0;
  for (char c : readme) lines += c == '\n' ? 1 : 0;
  INFO("README.md has " << lines << " lines");
  CHECK(lines <= kReadmeMaxLines);
}

TEST_CASE("nothing that ships cites research/, which is not in this repository", "[cli][docs]") {
  const fs::path root = t::source_dir();
  std::vector<std::string> citing;
  auto scan = [&](const fs::path& file) {
    if (t::read_bytes(file.string()).find("research/") != std::string::npos) {
      citing.push_back(file.lexically_relative(root).generic_string());
    }
  };
  scan(root / "README.md");
  for (const char* dir : {"src", "docs", "formats", "man"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      if (e.is_regular_file()) scan(e.path());
    }
  }
  std::string list;
  for (const std::string& f : citing) list += " " + f;
  INFO("files citing research/:" << list);
  CHECK(citing.empty());
}

}  // namespace t_cli_doc_links_test
