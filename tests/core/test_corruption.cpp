// The corrupting channel: a simulated capture sent through a serial line
// that loses newlines, truncates lines, injects control bytes, characters
// that cannot be part of a number, loses delimiters and prints banners in
// the middle. Every sample the parser accepts must be one of the samples
// sent (zero misreads), and its line counts must add up to the lines
// received. js/test/corruption.test.mjs runs the same channel through the
// wasm build.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdio>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "magcal/stream_parser.hpp"

using namespace magcal;

namespace {

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    return s;
  }
  double uniform() { return double(next() >> 11) / 9007199254740992.0; }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

using Sample = std::tuple<double, double, double>;

std::string with_checksum(const std::string& body) {
  unsigned x = 0;
  for (unsigned char c : body) x ^= c;
  char b[8];
  std::snprintf(b, sizeof b, "*%02X", x);
  return body + b;
}

// One capture's lines (without newlines) and the samples they hold.
std::vector<std::string> capture(Rng& rng, bool checksum, std::set<Sample>* sent) {
  std::vector<std::string> lines{"azimuth_deg,x,y"};
  for (int az = 0; az < 360; az += 45)
    for (int k = 0; k < 24; ++k) {
      const double x = double(static_cast<long>(rng.below(8000))) - 2500;
      const double y = double(static_cast<long>(rng.below(6000))) - 4000 + 0.5 * double(rng.below(2));
      char b[64];
      std::snprintf(b, sizeof b, "%d,%.0f,%.1f", az, x, y);
      lines.push_back(checksum ? with_checksum(b) : std::string(b));
      sent->insert({double(az), x, std::stod(b + std::string(b).rfind(',') + 1)});
    }
  return lines;
}

const char* const kNonNumber = "xq@!$%&?:zZ_";

// Corrupts one line so that its structure breaks (the classes of the issue).
std::string corrupt_structure(Rng& rng, const std::string& line, const std::string& next, bool* merged) {
  *merged = false;
  switch (rng.below(6)) {
    case 0:  // a lost newline: two whole lines in one
      *merged = true;
      return line + next;
    case 1: {  // truncated, keeping the newline: it loses at least one delimiter
      const std::size_t last = line.rfind(',');
      return line.substr(0, rng.below(last + 1));
    }
    case 2: {  // a control byte (NUL, framing garbage) somewhere in it
      std::string s = line;
      const char bytes[] = {'\0', '\x01', '\x1b', '\x7f', '\x08', '\x0b'};
      s.insert(s.begin() + static_cast<std::ptrdiff_t>(rng.below(s.size() + 1)), bytes[rng.below(sizeof bytes)]);
      return s;
    }
    case 3: {  // a character that cannot be part of a number, inside a field
      std::string s = line;
      const std::size_t at = 1 + rng.below(s.size() - 1);
      s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), kNonNumber[rng.below(12)]);
      return s;
    }
    case 4: {  // a lost delimiter
      std::string s = line;
      std::vector<std::size_t> commas;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == ',') commas.push_back(i);
      s.erase(commas[rng.below(commas.size())], 1);
      return s;
    }
    default: {  // the device resets mid-line: the partial line runs into its banner
      const std::string cut = line.substr(0, 1 + rng.below(line.size() - 1));
      return cut + "magcal rig v2 boot ok\r\nmagcal rig v2 ready";
    }
  }
}

// Changes or drops one digit: a well-formed line that only a checksum catches.
std::string corrupt_digit(Rng& rng, const std::string& line) {
  std::vector<std::size_t> digits;
  const std::size_t star = line.find('*');
  for (std::size_t i = 0; i < std::min(star, line.size()); ++i)
    if (line[i] >= '0' && line[i] <= '9') digits.push_back(i);
  std::string s = line;
  const std::size_t at = digits[rng.below(digits.size())];
  if (rng.below(2)) {
    s.erase(at, 1);
  } else {
    char d = static_cast<char>('0' + rng.below(9));
    if (d >= s[at]) ++d;
    s[at] = d;
  }
  return s;
}

struct Outcome {
  std::size_t accepted = 0, misread = 0;
  bool counts_add_up = true;
};

Outcome run(std::uint64_t seed, bool checksum, bool digits_only) {
  Rng rng{seed * 0x9E3779B97F4A7C15ull + 1};
  std::set<Sample> sent;
  const std::vector<std::string> lines = capture(rng, checksum, &sent);
  std::string text = lines[0] + "\r\n";
  std::size_t newlines = 1;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::string out = lines[i];
    if (rng.uniform() < 0.15) {
      if (digits_only) {
        out = corrupt_digit(rng, lines[i]);
      } else {
        bool merged = false;
        out = corrupt_structure(rng, lines[i], i + 1 < lines.size() ? lines[i + 1] : lines[i], &merged);
        if (merged) ++i;
      }
    }
    for (char c : out) newlines += c == '\n';
    text += out + (rng.below(2) ? "\r\n" : "\n");
    ++newlines;
  }
  StreamParser p;
  std::vector<ParsedSample> got;
  // Chunks of random size, as a serial port delivers them.
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng.below(64), text.size() - at);
    REQUIRE(p.feed(text.data() + at, n, got).status == Status::ok);
    at += n;
  }
  REQUIRE(p.finish(got).status == Status::ok);
  Outcome o;
  o.accepted = got.size();
  for (const ParsedSample& s : got) o.misread += sent.count({s.azimuth_deg, s.x, s.y}) == 0;
  const LineCounts& c = p.counts();
  o.counts_add_up = c.lines == newlines && c.samples + c.skipped + c.header + c.rejected == c.lines &&
                    c.samples == got.size();
  return o;
}

}  // namespace

TEST_CASE("corrupting channel: structural corruption never gives a misread sample") {
  std::size_t accepted = 0, misread = 0, bad_counts = 0;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    const Outcome o = run(seed, false, false);
    accepted += o.accepted, misread += o.misread, bad_counts += !o.counts_add_up;
  }
  MESSAGE("structural: " << accepted << " samples accepted over 1000 captures, " << misread << " misread");
  CHECK(misread == 0);
  CHECK(bad_counts == 0);
  CHECK(accepted > 1000 * 192 * 80 / 100);  // about 85% of the lines are untouched
}

TEST_CASE("corrupting channel: with checksums, changed and dropped digits are rejected too") {
  std::size_t accepted = 0, misread = 0, bad_counts = 0;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    for (bool digits_only : {true, false}) {
      const Outcome o = run(seed, true, digits_only);
      accepted += o.accepted, misread += o.misread, bad_counts += !o.counts_add_up;
    }
  }
  MESSAGE("checksummed: " << accepted << " samples accepted over 2000 captures, " << misread << " misread");
  CHECK(misread == 0);
  CHECK(bad_counts == 0);
  CHECK(accepted > 2000 * 192 * 80 / 100);
}

TEST_CASE("corrupting channel: without checksums, a changed digit is a well-formed line") {
  // The parser cannot tell such a line from a real one: this documents the
  // limit that checksums (and the robust fit downstream) exist for.
  std::size_t misread = 0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) misread += run(seed, false, true).misread;
  CHECK(misread > 0);
}
