#include <doctest/doctest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <vector>
#include <string>

#include "magcal/stream_parser.hpp"

using namespace magcal;

namespace {
std::vector<ParsedSample> parse_all(const std::string& text, ParserOptions o, StreamParser* keep = nullptr,
                                    std::size_t chunk = 0) {
  StreamParser p(o);
  std::vector<ParsedSample> out;
  if (chunk == 0) {
    REQUIRE(p.feed(text.data(), text.size(), out).status == Status::ok);
  } else {
    for (std::size_t i = 0; i < text.size(); i += chunk)
      REQUIRE(p.feed(text.data() + i, std::min(chunk, text.size() - i), out).status == Status::ok);
  }
  REQUIRE(p.finish(out).status == Status::ok);
  if (keep) *keep = p;
  return out;
}
}  // namespace

const std::string kCsv =
    "\xEF\xBB\xBF# capture of rig 4\r\nazimuth_deg,x,y\r\n0,1520,-3211\r\n\r\n0,1521.5,-3200\r\n"
    "45,oops,12\r\n45,-1e3,2.5e2\r\n45,7,8";

TEST_CASE("CSV with BOM, comment, header, CRLF, blank line and a bad line") {
  StreamParser p;
  auto s = parse_all(kCsv, {}, &p);
  REQUIRE(s.size() == 4);
  CHECK(s[0].azimuth_deg == 0);
  CHECK(s[0].x == 1520);
  CHECK(s[0].y == -3211);
  CHECK(s[2].x == -1000);
  CHECK(s[2].y == 250);
  CHECK(s[3].line == 8);
  REQUIRE(p.rejected_count() == 1);
  CHECK(p.rejected()[0].line == 6);
  CHECK(p.rejected()[0].reason == Status::parse_error);
  CHECK(p.rejected()[0].message.find("'oops'") != std::string::npos);
  CHECK(p.header().size() == 3);
}

TEST_CASE("chunks split at every byte position give the same samples") {
  const auto whole = parse_all(kCsv, {});
  for (std::size_t split = 1; split < kCsv.size(); ++split) {
    StreamParser p;
    std::vector<ParsedSample> out;
    p.feed(kCsv.data(), split, out);
    p.feed(kCsv.data() + split, kCsv.size() - split, out);
    p.finish(out);
    REQUIRE(out.size() == whole.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      CHECK(out[i].x == whole[i].x);
      CHECK(out[i].line == whole[i].line);
    }
    CHECK(p.rejected_count() == 1);
  }
  const auto bytewise = parse_all(kCsv, {}, nullptr, 1);
  CHECK(bytewise.size() == whole.size());
}

TEST_CASE("tab, semicolon and space separated input") {
  for (const char* text : {"x\ty\n1\t2\n3\t4\n", "x;y\n1;2\n3;4\n", "1 2\n3   4\n", "  1, 2\n3 ,4 \n"}) {
    CAPTURE(text);
    auto s = parse_all(text, {});
    REQUIRE(s.size() == 2);
    CHECK(s[1].x == 3);
    CHECK(s[1].y == 4);
    CHECK(std::isnan(s[1].azimuth_deg));
  }
}

TEST_CASE("columns by name and by index; the real data files' layouts") {
  ParserOptions byname;
  byname.x.name = "mag_y";
  byname.y.name = "mag_z";
  auto s = parse_all("t_s,mag_x,mag_y,mag_z\n0.01,0.25,-0.28,-0.39\n", byname);
  REQUIRE(s.size() == 1);
  CHECK(s[0].x == -0.28);
  CHECK(s[0].y == -0.39);
  CHECK(s[0].t == 0.01);  // t_s is found as the time column
  ParserOptions byidx;
  byidx.x.index = 2;
  byidx.y.index = 3;
  auto t = parse_all("1,-576458301540,-0.17579799999999995,-0.06372099999999983\n", byidx);
  REQUIRE(t.size() == 1);
  CHECK(t[0].x == -0.17579799999999995);
  ParserOptions missing;
  missing.x.name = "nope";
  missing.y.name = "y";
  StreamParser p;
  auto u = parse_all("x,y\n1,2\n", missing, &p);
  CHECK(u.empty());
  CHECK(p.rejected_count() >= 1);
  CHECK(p.rejected()[0].message.find("no column named 'nope'") != std::string::npos);
}

TEST_CASE("non-finite and non-decimal numbers are rejected, not parsed") {
  StreamParser p;
  auto s = parse_all("x,y\nnan,1\ninf,2\n0x10,3\n1e999,4\n5,6\n", {}, &p);
  REQUIRE(s.size() == 1);
  CHECK(p.rejected_count() == 4);
}

TEST_CASE("a line past the limit is rejected with bounded memory") {
  ParserOptions o;
  o.max_line_length = 64;
  StreamParser p(o);
  std::vector<ParsedSample> out;
  std::string big(10 * 1024 * 1024, '7');  // 10 MB without a newline
  for (std::size_t i = 0; i < big.size(); i += 65536) p.feed(big.data() + i, 65536, out);
  p.feed("\n1,2\n", 5, out);
  p.finish(out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].line == 2);
  REQUIRE(p.rejected_count() == 1);
  CHECK(p.rejected()[0].reason == Status::line_too_long);
  CHECK(p.rejected()[0].line == 1);
}

TEST_CASE("binary garbage and invalid UTF-8 are rejected line by line and shown escaped") {
  StreamParser p;
  const std::string text = std::string("x,y\n\xff\xfe\x00\x01,2\n1,2\n", 15);
  auto s = parse_all(text, {}, &p);
  REQUIRE(s.size() == 1);
  REQUIRE(p.rejected_count() == 1);
  CHECK(p.rejected()[0].message.find("\\xFF") != std::string::npos);
}

TEST_CASE("group_by_azimuth keeps first-appearance order and merges repeated blocks") {
  auto s = parse_all("azimuth_deg,x,y\n90,1,1\n0,2,2\n90,3,3\n", {});
  const SampleSets g = group_by_azimuth(s).value;
  REQUIRE(g.azimuth_deg.size() == 2);
  CHECK(g.azimuth_deg[0] == 90);
  CHECK(g.xy[0].size() == 4);
  CHECK(g.line[0][1] == 4);
}

TEST_CASE("a device banner before the data is a stray line, not a header") {
  StreamParser p;
  // "boot ok" looks like a two-column header with spaces; the data uses commas.
  auto s = parse_all("boot ok\n1500,-900\n1510,-880\n", {}, &p);
  REQUIRE(s.size() == 2);
  CHECK(s[0].x == 1500);
  CHECK(s[1].y == -880);
  REQUIRE(p.rejected().size() == 1);
  CHECK(p.rejected()[0].line == 1);
  CHECK(p.rejected()[0].message.find("(a device banner?): 'boot ok'") != std::string::npos);

  // A banner, then the real header: its names choose the columns, and every
  // split of the input into chunks gives the same samples.
  const std::string text = "magcal v1 ready\r\nt,x,y\r\n0.01,1500,-900\r\n0.02,1510,-880\r\n";
  for (std::size_t chunk : {0, 1, 3, 7}) {
    StreamParser q;
    auto t = parse_all(text, {}, &q, chunk);
    REQUIRE(t.size() == 2);
    CHECK(t[0].x == 1500);
    CHECK(t[0].t == 0.01);
    CHECK(q.rejected().size() == 1);
    CHECK(q.rejected()[0].line == 1);
  }
}

TEST_CASE("a header followed by a truncated line stays the header") {
  StreamParser p;
  // The short line suggests no other delimiter: the header keeps its columns.
  auto s = parse_all("t,x,y\n1500\n0.5,1500,-900\n", {}, &p);
  REQUIRE(s.size() == 1);
  CHECK(s[0].x == 1500);
  CHECK(s[0].t == 0.5);
  REQUIRE(p.rejected().size() == 1);
  CHECK(p.rejected()[0].line == 2);
  // A header with a trailing delimiter on the data lines is still the header.
  auto u = parse_all("x,y\n1,2,\n3,4,\n", {});
  REQUIRE(u.size() == 2);
  CHECK(u[1].x == 3);
  // An explicit delimiter: nothing is re-detected.
  ParserOptions o;
  o.delimiter = ' ';
  StreamParser q(o);
  auto v = parse_all("boot ok\n1500,-900\n", o, &q);
  CHECK(v.empty());
  CHECK(q.rejected_count() == 2);  // the banner, and a one-field line under ' '
}

// A plain delimited line is split in one pass (StreamParser::split_plain),
// every other line by the stages. A checksum on every line turns the one
// pass off (checksummed lines must be verified), so the same text with and
// without checksums compares the two: the same samples, counts and
// rejected lines, on lines mutated with every byte that decides between
// them (space, tab, quote, control bytes, DEL, UTF-8, delimiters).
TEST_CASE("the one-pass split of plain lines reads what the stages read") {
  const char alphabet[] = {' ', '\t', '"', ',', ';', 'x', 'e', '.', '-', '+', '\x01', '\x02', '\x7f', '\xc3', '0', '9', '\r', '#'};
  std::uint64_t state = 12345;
  auto rnd = [&](std::uint64_t n) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (state >> 33) % n;
  };
  auto checksummed = [](const std::string& l) {
    unsigned x = 0;
    for (unsigned char c : l) x ^= c;
    char b[4];
    std::snprintf(b, sizeof b, "*%02X", x);
    return l + b;
  };
  std::string plain = "azimuth_deg,x,y\n", summed = plain, crlf = "azimuth_deg,x,y\r\n";
  for (int i = 0; i < 4000; ++i) {
    std::string l = std::to_string(45 * rnd(8)) + "," + std::to_string(int(rnd(8000)) - 4000) + "," +
                    std::to_string(int(rnd(8000)) - 4000) + (rnd(4) == 0 ? ".5" : "");
    for (std::uint64_t m = rnd(3) == 0 ? 1 + rnd(3) : 0; m > 0; --m) {
      const std::size_t at = rnd(l.size() + 1);
      if (rnd(2)) l.insert(at, 1, alphabet[rnd(sizeof alphabet)]);
      else if (at < l.size()) l[at] = alphabet[rnd(sizeof alphabet)];
    }
    if (rnd(50) == 0) l += ",";  // a trailing delimiter
    // The parser trims a line's ends before its checksum is read: so does the test.
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!l.empty() && space(l.back())) l.pop_back();
    while (!l.empty() && space(l.front())) l.erase(0, 1);
    if (l.empty() || l[0] == '#') continue;
    plain += l + "\n";
    summed += checksummed(l) + "\n";
    crlf += l + "\r\n";
  }
  auto parse = [](const std::string& text, StreamParser& p) {
    std::vector<ParsedSample> out;
    p.feed(text.data(), text.size(), out);
    p.finish(out);
    return out;
  };
  ParserOptions po;
  po.max_rejects_kept = 100000;
  StreamParser a(po), b(po);
  const auto sa = parse(plain, a), sb = parse(summed, b);
  CHECK(b.checksummed());
  CHECK_FALSE(a.checksummed());
  REQUIRE(sa.size() == sb.size());
  CHECK(sa.size() > 2000);
  for (std::size_t i = 0; i < sa.size(); ++i) {
    CHECK(sa[i].line == sb[i].line);
    CHECK(sa[i].x == sb[i].x);
    CHECK(sa[i].y == sb[i].y);
    CHECK(sa[i].azimuth_deg == sb[i].azimuth_deg);
  }
  const LineCounts ca = a.counts(), cb = b.counts();
  CHECK(ca.lines == cb.lines);
  CHECK(ca.samples == cb.samples);
  CHECK(ca.skipped == cb.skipped);
  CHECK(ca.rejected == cb.rejected);
  CHECK(ca.rejected > 300);
  REQUIRE(a.rejected().size() == b.rejected().size());
  for (std::size_t i = 0; i < a.rejected().size(); ++i) {
    CHECK(a.rejected()[i].line == b.rejected()[i].line);
    CHECK(a.rejected()[i].reason == b.rejected()[i].reason);
  }
  // CRLF line ends read as LF ones, in blocks cut at every 61st byte (so
  // lines, and CR LF pairs, straddle the blocks).
  StreamParser c(po);
  std::vector<ParsedSample> sc;
  for (std::size_t at = 0; at < crlf.size(); at += 61) c.feed(crlf.data() + at, std::min<std::size_t>(61, crlf.size() - at), sc);
  c.finish(sc);
  REQUIRE(sc.size() == sa.size());
  for (std::size_t i = 0; i < sa.size(); ++i) CHECK((sc[i].line == sa[i].line && sc[i].x == sa[i].x && sc[i].y == sa[i].y));
  CHECK(c.counts().rejected == ca.rejected);
  CHECK(c.rejected().size() == a.rejected().size());
}

TEST_CASE("the one pass reads a column chosen twice, and a tab-delimited line with leading tabs, as the stages do") {
  // One column for two values (x and y, x and time, x and the azimuth):
  // the one pass kept only the last role's value and limit (x read as 0, a
  // value beyond x's limit accepted under time's).
  ParserOptions same;
  same.x.index = 0, same.y.index = 0, same.delimiter = ',';
  auto s = parse_all("1\n2\n-3.5\n", same);
  REQUIRE(s.size() == 3);
  CHECK((s[1].x == 2 && s[1].y == 2 && s[2].x == -3.5 && s[2].y == -3.5));
  ParserOptions timed;
  timed.x.index = 0, timed.y.index = 1, timed.time.index = 0;
  StreamParser p;
  s = parse_all("1,2\n3,4\n1e16,5\n", timed, &p);
  REQUIRE(s.size() == 2);
  CHECK((s[1].x == 3 && s[1].y == 4 && s[1].t == 3));
  REQUIRE(p.rejected().size() == 1);
  CHECK(p.rejected()[0].line == 3);
  CHECK(p.rejected()[0].message == "column 0 (x): 1e16 is beyond the limit +-1e+15");
  ParserOptions azx;
  azx.azimuth.index = 1, azx.x.index = 1, azx.y.index = 2;
  s = parse_all("0,10,2\n1,20,4\n2,2e6,5\n", azx, &p);
  REQUIRE(s.size() == 2);
  CHECK((s[1].x == 20 && s[1].azimuth_deg == 20 && s[1].y == 4));
  REQUIRE(p.rejected().size() == 1);
  CHECK(p.rejected()[0].message == "column 1 (azimuth): 2e6 is beyond the limit +-1e+06");
  // The stages trim a line's leading tabs before splitting it: "\t3\t4" has
  // two fields, not three (the one pass read x = 3, y = 4).
  s = parse_all("n\tx\ty\n0\t1\t2\n\t3\t4\n5\t6\t7\t\n", ParserOptions{}, &p);
  REQUIRE(s.size() == 2);
  CHECK((s[0].line == 2 && s[1].line == 4 && s[1].x == 6 && s[1].y == 7));
  REQUIRE(p.rejected().size() == 1);
  CHECK(p.rejected()[0].line == 3);
  CHECK(p.rejected()[0].message == "2 fields where the header (line 1) has 3 (a truncated line?): '3\\x094'");
}

TEST_CASE("a text column named time is read only when a time selection asks for it; ISO 8601 stamps are seconds") {
  // An R export's time stamps: no time selection, so no time asked for, and
  // every line a sample (this was a PARSE_ERROR on every line).
  StreamParser p;
  auto s = parse_all("time,x,y\n2013-03-25 16:34:00,1,2\n2013-03-25 16:34:01.5,3,4\n", {}, &p);
  REQUIRE(s.size() == 2);
  CHECK(p.rejected_count() == 0);
  CHECK(s[0].x == 1);
  CHECK(s[1].t == 1.5);  // stamps: seconds since the first
  // Text that is no time: the column is ignored, not read.
  StreamParser q;
  s = parse_all("time,x,y\nmonday,1,2\ntuesday,3,4\n", {}, &q);
  REQUIRE(s.size() == 2);
  CHECK(q.rejected_count() == 0);
  CHECK_FALSE(q.has_time());
  CHECK(std::isnan(s[0].t));
  // Asked for: the selection works in seconds since the first stamp, across a
  // zone, a 'T' and a day boundary; text in the column is then rejected.
  ParserOptions o;
  o.time_min = 60, o.time_max = 86400;
  StreamParser r(o);
  s = parse_all("time,x,y\n2020-02-28T23:59:00Z,1,2\n2020-02-29T00:00:00+00:00,3,4\n2020-02-29 01:00:00+01:00,5,6\n"
                "2020-02-29T23:59:30-00:30,7,8\nlater,9,10\n",
                o, &r);
  REQUIRE(s.size() == 2);
  CHECK(s[0].x == 3);
  CHECK(s[0].t == 60);
  CHECK(s[1].x == 5);  // 01:00+01:00 is 00:00 UTC
  CHECK(r.counts().unselected == 2);
  REQUIRE(r.rejected_count() == 1);
  CHECK(r.rejected()[0].line == 6);
  CHECK(r.rejected()[0].message.find("column 0 'time' (time): 'later' is neither a finite decimal number nor an ISO 8601 "
                                     "time stamp (the time column holds ISO 8601 time stamps since line 2)") !=
        std::string::npos);
  const LineCounts c = r.counts();
  CHECK(c.samples + c.skipped + c.unselected + c.header + c.rejected == c.lines);
  // Chosen by name, a numeric time column is read as before.
  ParserOptions by;
  by.time.name = "t_s";
  s = parse_all("t_s,x,y\n0.5,1,2\n", by);
  CHECK(s[0].t == 0.5);
}

TEST_CASE("impossible time stamps are not times") {
  ParserOptions o;
  o.time.name = "time";
  for (const char* bad : {"2021-02-29 00:00:00", "2021-13-01 00:00", "2021-01-01 24:00", "2021-01-01", "2021-01-01 10:61",
                          "2021-01-01T10:00:00+25:00", "2021-01-01T10:00:00.", "2021-1-01 10:00"}) {
    StreamParser p(o);
    std::vector<ParsedSample> out;
    const std::string text = std::string("time,x,y\n") + bad + ",1,2\n";
    p.feed(text.data(), text.size(), out);
    p.finish(out);
    CHECK_MESSAGE(p.rejected_count() == 1, bad);
  }
}

TEST_CASE("header-less lines of 4 or more numbers: one error naming the columns to choose, not one per line") {
  StreamParser p;
  std::vector<ParsedSample> out;
  std::string text;
  for (int i = 0; i < 20; ++i) text += std::to_string(i) + ",2,3,4\n";
  const Error e = p.feed(text.data(), text.size(), out);
  CHECK(e.status == Status::invalid_argument);
  CHECK(e.message == "line 1: 4 columns and no header: cannot tell which hold x and y (or an azimuth); choose them by "
                     "0-based index, 0 to 3");
  CHECK(p.rejected_count() == 1);  // the line that raised it; the rest are not read
  CHECK(out.empty());
  // Chosen, they are read.
  ParserOptions o;
  o.x.index = 2, o.y.index = 3;
  CHECK(parse_all(text, o).size() == 20);
}

TEST_CASE("an IMU log's az (accelerometer z beside ax and ay) is not taken for the azimuth") {
  StreamParser p;
  const auto s = parse_all("ax,ay,az,mx,my,mz\n-0.09,0.14,-1.02,-0.13,0.27,-0.17\n0.01,0.02,-0.99,-0.12,0.28,-0.16\n", {}, &p);
  REQUIRE(s.size() == 2);
  CHECK_FALSE(p.has_azimuth());
  CHECK(s[0].x == doctest::Approx(-0.13));
  CHECK(std::isnan(s[0].azimuth_deg));
  // A lone az column is still the azimuth, and an explicit choice is kept.
  StreamParser q;
  const auto t = parse_all("az,mx,my\n90,1,2\n", {}, &q);
  CHECK(q.has_azimuth());
  CHECK(t[0].azimuth_deg == 90);
  ParserOptions o;
  o.azimuth.name = "az";
  StreamParser r(o);
  const auto u = parse_all("ax,ay,az,mx,my\n0,0,45,1,2\n", o, &r);
  CHECK(u[0].azimuth_deg == 45);
}
