// libFuzzer target for the strings that reach gnuplot scripts (bench/report/gnuplot.hpp). For any
// text, quote() must be single-quoted literals joined only by ` . "'" . ` (a quote as data), hold no
// control character (a newline would end the command and start another), and read back as the
// text with control characters as spaces; safe_name() must accept only [A-Za-z0-9._-] names not
// starting with '.' or '-'. A broken invariant aborts with the input kept.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/report/gnuplot.hpp"

namespace {

[[noreturn]] void broken(const char* what, const std::string& text, const std::string& quoted) {
  std::fprintf(stderr, "gnuplot invariant broken: %s\n  text (%zu bytes)\n  quoted: %s\n", what, text.size(),
               quoted.c_str());
  std::abort();
}

// What the literal means to gnuplot, walking it as gnuplot's scanner would; breaks on anything else.
std::string read_back(const std::string& q, const std::string& text) {
  static const std::string kJoin = " . \"'\" . ";
  std::string value;
  std::size_t i = 0;
  for (;;) {
    if (i >= q.size() || q[i] != '\'') broken("a literal does not open with a single quote", text, q);
    const std::size_t close = q.find('\'', i + 1);
    if (close == std::string::npos) broken("a literal is not closed", text, q);
    value.append(q, i + 1, close - i - 1);  // inside single quotes: no escapes, no ` or @ expansion
    i = close + 1;
    if (i == q.size()) return value;
    if (q.compare(i, kJoin.size(), kJoin) != 0) broken("code other than the quote join between literals", text, q);
    value += '\'';
    i += kJoin.size();
  }
}

bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string q = rrb::gnuplot::quote(text);
  for (char c : q)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) broken("a control character in the literal", text, q);
  std::string shown;
  for (char c : text) shown += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? ' ' : c;
  if (read_back(q, text) != shown) broken("the literal does not read back as the text", text, q);

  bool name = !text.empty() && text.front() != '.' && text.front() != '-';
  for (char c : text) name = name && name_char(c);
  if (rrb::gnuplot::safe_name(text) != name) broken("safe_name disagrees with its definition", text, q);
  if (name && q != "'" + text + "'") broken("a safe name is not its own plain literal", text, q);
  return 0;
}
