// A minimal XML well-formedness check for the SVG tests: balanced tags, quoted attributes,
// valid entities, one root element. Returns "" when well-formed, else what is wrong.
#pragma once

#include <cctype>
#include <string>
#include <vector>

namespace fabric::bench::testing {

inline bool ValidEntity(const std::string& s, size_t amp) {
  for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"}) {
    if (s.compare(amp, std::char_traits<char>::length(e), e) == 0) return true;
  }
  if (s.compare(amp, 2, "&#") == 0) {
    size_t i = amp + 2;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    return i > amp + 2 && i < s.size() && s[i] == ';';
  }
  return false;
}

inline std::string XmlProblem(const std::string& s, std::string* root = nullptr) {
  std::vector<std::string> stack;
  int roots = 0;
  size_t i = 0;
  auto name_at = [&](size_t& k) {
    const size_t start = k;
    while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '-' || s[k] == ':' || s[k] == '_')) ++k;
    return s.substr(start, k - start);
  };
  while (i < s.size()) {
    if (s[i] == '&') {
      if (!ValidEntity(s, i)) return "bad entity at " + std::to_string(i);
      ++i;
    } else if (s[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return "text outside the root";
      ++i;
    } else if (s.compare(i, 2, "<?") == 0) {
      const size_t end = s.find("?>", i);
      if (end == std::string::npos) return "unterminated <?";
      i = end + 2;
    } else if (s.compare(i, 4, "<!--") == 0) {
      const size_t end = s.find("-->", i);
      if (end == std::string::npos) return "unterminated comment";
      i = end + 3;
    } else if (s.compare(i, 2, "</") == 0) {
      size_t k = i + 2;
      const std::string name = name_at(k);
      if (k >= s.size() || s[k] != '>') return "bad closing tag " + name;
      if (stack.empty() || stack.back() != name) return "mismatched </" + name + ">";
      stack.pop_back();
      i = k + 1;
    } else {
      size_t k = i + 1;
      const std::string name = name_at(k);
      if (name.empty()) return "empty tag name at " + std::to_string(i);
      if (stack.empty()) {
        ++roots;
        if (root) *root = name;
      }
      // attributes: name="value"
      while (true) {
        while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
        if (k >= s.size()) return "unterminated tag " + name;
        if (s[k] == '>' || s.compare(k, 2, "/>") == 0) break;
        const std::string attr = name_at(k);
        if (attr.empty() || k >= s.size() || s[k] != '=') return "bad attribute in " + name;
        ++k;
        if (k >= s.size() || (s[k] != '"' && s[k] != '\'')) return "unquoted attribute " + attr;
        const char quote = s[k++];
        const size_t end = s.find(quote, k);
        if (end == std::string::npos) return "unterminated attribute " + attr;
        for (size_t a = k; a < end; ++a) {
          if (s[a] == '<') return "< in attribute " + attr;
          if (s[a] == '&' && !ValidEntity(s, a)) return "bad entity in attribute " + attr;
        }
        k = end + 1;
      }
      if (s[k] == '>') {
        stack.push_back(name);
        i = k + 1;
      } else {
        i = k + 2;
      }
    }
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return "expected one root element, found " + std::to_string(roots);
  return "";
}

inline int CountOccurrences(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

}  // namespace fabric::bench::testing
