#include "args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace plumbline::cli {

bool Args::Has(const std::string& flag) const {
  return std::find(flags.begin(), flags.end(), flag) != flags.end();
}

std::optional<std::string> Args::Get(const std::string& key) const {
  const auto it = options.find(key);
  if (it == options.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> Args::GetAll(const std::string& key) const {
  std::vector<std::string> out;
  for (auto [it, end] = options.equal_range(key); it != end; ++it) out.push_back(it->second);
  return out;
}

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseInt(const std::string& text, long* out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  *out = v;
  return true;
}

bool ParseNumberList(const std::string& text, int n, std::vector<double>* out) {
  out->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    double v;
    if (!ParseDouble(
            text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), &v))
      return false;
    out->push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return static_cast<int>(out->size()) == n;
}

std::string ParseArgs(int argc, char** argv, int first, const std::vector<std::string>& value_keys,
                      const std::vector<std::string>& flag_keys, Args* out) {
  auto known = [](const std::vector<std::string>& keys, const std::string& k) {
    return std::find(keys.begin(), keys.end(), k) != keys.end();
  };
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      out->positional.push_back(a);
      continue;
    }
    std::string value;
    bool has_value = false;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_value = true;
    }
    if (known(value_keys, a)) {
      if (!has_value) {
        if (i + 1 >= argc) return a + " needs a value";
        value = argv[++i];
      }
      out->options.emplace(a, value);
    } else if (known(flag_keys, a) && !has_value) {
      out->flags.push_back(a);
    } else {
      return "unknown option " + a;
    }
  }
  return "";
}

}  // namespace plumbline::cli
