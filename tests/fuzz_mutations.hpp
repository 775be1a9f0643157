#pragma once
// Mutations of valid inputs for the fuzz tests: a small seeded generator (the same cases on every
// platform and standard library) and edits of bytes and lines.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace dunes::test {

// splitmix64: fast, and its sequence does not depend on the standard library.
class Random {
public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
  template <class T> const T& pick(const std::vector<T>& items) {
    return items[below(items.size())];
  }

private:
  std::uint64_t state_;
};

// A setting of a fuzz test from the environment (longer runs by hand), else its CI value.
inline std::uint64_t fuzz_setting(const char* name, std::uint64_t ci_value) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : ci_value;
}

// Offsets where each line of `text` begins (at least one: 0).
inline std::vector<std::size_t> line_starts(const std::string& text) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i + 1 < text.size(); ++i)
    if (text[i] == '\n')
      starts.push_back(i + 1);
  return starts;
}

inline std::string line_at(const std::string& text, std::size_t start) {
  const std::size_t end = text.find('\n', start);
  return text.substr(start, end == std::string::npos ? std::string::npos : end - start + 1);
}

// Inserts a random line of `other` before a random line of `text`.
inline std::string splice_lines(std::string text, const std::string& other, Random& random) {
  const auto from = line_starts(other), to = line_starts(text);
  std::string line = line_at(other, from[random.below(from.size())]);
  if (line.empty() || line.back() != '\n')
    line += '\n';
  return text.insert(to[random.below(to.size())], line);
}

// Deletes, duplicates or swaps whole lines.
inline std::string edit_lines(std::string text, Random& random) {
  const auto starts = line_starts(text);
  const std::size_t a = starts[random.below(starts.size())];
  const std::string line = line_at(text, a);
  switch (random.below(3)) {
  case 0:
    return text.erase(a, line.size());
  case 1:
    return text.insert(a, line);
  default: { // move the line elsewhere
    text.erase(a, line.size());
    const auto rest = line_starts(text);
    return text.insert(rest[random.below(rest.size())], line);
  }
  }
}

// Flips a bit, writes a byte (from `alphabet` when it is not empty), deletes or duplicates a
// run of bytes, or truncates.
inline std::string edit_bytes(std::string data, Random& random, std::string_view alphabet = "") {
  if (data.empty())
    return data;
  const std::size_t at = random.below(data.size());
  const std::size_t run = 1 + random.below(std::min<std::size_t>(64, data.size() - at));
  switch (random.below(5)) {
  case 0:
    data[at] = static_cast<char>(data[at] ^ (1 << random.below(8)));
    return data;
  case 1:
    data[at] = alphabet.empty() || random.below(4) == 0 ? static_cast<char>(random.below(256))
                                                        : alphabet[random.below(alphabet.size())];
    return data;
  case 2:
    return data.erase(at, run);
  case 3:
    return data.insert(at, data.substr(at, run));
  default:
    return data.substr(0, at);
  }
}

} // namespace dunes::test
