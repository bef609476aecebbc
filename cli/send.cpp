// magcal send: a calibration to a device over a POSIX serial port (termios),
// through the core's device protocol (magcal/device_protocol.hpp): SET, the
// ACK or NAK, the version-1 fallback the core decides, GET and the read-back
// compared. The bytes are the core's, the same the Node CLI and the page send.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "args.hpp"
#include "commands.hpp"
#include "errors.hpp"
#include "input.hpp"
#include "magcal/device_protocol.hpp"

namespace dev = magcal::device;

namespace {

constexpr char kSendCmd[] = "send";  // the command, in its messages

dev::DeviceCalibration device_calibration(const magcal::Calibration& c) {
  dev::DeviceCalibration d;
  d.K = {c.K(0, 0), c.K(0, 1), c.K(1, 0), c.K(1, 1)};
  d.b = {c.b(0), c.b(1)};
  d.has_offset = c.has_azimuth_offset;
  d.m = {c.m(0), c.m(1)};
  d.n = {c.n(0), c.n(1)};
  d.correction = c.correction;
  return d;
}

bool baud_constant(long long baud, speed_t* out) {
  static const struct {
    long long baud;
    speed_t code;
  } table[] = {{9600, B9600},     {19200, B19200},   {38400, B38400},   {57600, B57600},
               {115200, B115200}, {230400, B230400}, {460800, B460800}, {921600, B921600}};
  for (const auto& e : table)
    if (e.baud == baud) {
      *out = e.code;
      return true;
    }
  return false;
}

// The port, raw 8N1 at `baud`, or -1 with errno set.
int open_port(const std::string& path, speed_t baud) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return -1;
  termios t{};
  if (tcgetattr(fd, &t) == 0) {  // not a terminal (a pipe, a file): used as it is
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    cfsetispeed(&t, baud);
    cfsetospeed(&t, baud);
    if (tcsetattr(fd, TCSANOW, &t) != 0) {
      const int e = errno;
      ::close(fd);
      errno = e;
      return -1;
    }
  }
  return fd;
}

bool write_all(int fd, const std::string& bytes) {
  std::size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (n > 0) {
      at += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return false;
    } else {
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 100);
    }
  }
  return true;
}

// The device's bytes as lines; next() skips what is not a magcal message (the
// device keeps printing samples) and gives up after the timeout.
class Link {
 public:
  Link(int fd, int timeout_ms) : fd_(fd), timeout_ms_(timeout_ms) {}
  bool send(const std::string& bytes) { return write_all(fd_, bytes); }
  // The next magcal line (well-formed or broken), or false after the timeout.
  bool next(dev::DeviceMessage* out) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms_);
    for (;;) {
      std::string line;
      while (take_line(&line)) {
        *out = dev::parse_line(line);
        if (out->kind != dev::LineKind::not_magcal) return true;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buf[512];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) pending_.append(buf, static_cast<std::size_t>(n));
      if (pending_.size() > 16 * dev::max_line_v2) pending_.erase(0, pending_.size() - dev::max_line_v2);
    }
  }

 private:
  bool take_line(std::string* line) {
    const std::size_t nl = pending_.find('\n');
    if (nl == std::string::npos) return false;
    *line = pending_.substr(0, nl + 1);
    pending_.erase(0, nl + 1);
    return true;
  }
  int fd_;
  int timeout_ms_;
  std::string pending_;
};

struct Outcome {
  bool ok = false;
  std::string code;     // the NAK code, TIMEOUT, BAD_REPLY or MISMATCH when not ok
  std::string message;  // for the user
};

std::string nak_text(const std::string& code) {
  const char* m = dev::nak_meaning(code);
  return "NAK " + code + ", " + (m ? m : "a code this host does not know");
}

// One SET and the device's answers to it (and, with read_back, GET).
Outcome send_set(Link& link, const dev::SetPacket& set, bool read_back, int timeout_ms) {
  if (!link.send(set.line)) return {false, "WRITE", std::string("cannot write: ") + std::strerror(errno)};
  dev::DeviceMessage ack;
  if (!link.next(&ack))
    return {false, "TIMEOUT",
            "no answer from the device within " + std::to_string(timeout_ms) + " ms (is it running a magcal receiver?)"};
  if (ack.kind == dev::LineKind::bad_message) return {false, "BAD_REPLY", "the device's answer is unreadable: " + ack.error};
  if (ack.verb == "NAK") {
    const std::string code = ack.fields.empty() ? "?" : ack.fields[0];
    return {false, code, "the device refused the calibration: " + nak_text(code) + "; nothing was stored"};
  }
  if (ack.verb != "ACK" || ack.fields.size() != 2 || ack.fields[0] != set.id || ack.fields[1] != set.crc)
    return {false, "MISMATCH", "the device acknowledged something else (" + ack.verb + ")"};
  if (!read_back) return {true, "", "stored on the device as " + set.id + " (acknowledged)"};
  if (!link.send(dev::encode_get())) return {false, "WRITE", std::string("cannot write: ") + std::strerror(errno)};
  dev::DeviceMessage cal;
  if (!link.next(&cal))
    return {false, "TIMEOUT", "acknowledged, but no read-back within " + std::to_string(timeout_ms) + " ms"};
  const dev::ReadBack rb = dev::check_readback(cal, set);
  if (!rb.ok) {
    std::string why;
    for (const std::string& p : rb.problems) why += (why.empty() ? "" : "; ") + p;
    return {false, "MISMATCH", "the read-back differs from what was sent: " + why};
  }
  return {true, "",
          "stored on the device as " + set.id + " and read back equal (" + std::to_string(rb.values.size()) +
              " values within float precision)"};
}

struct SendOptions {
  std::string id;
  long long baud = 115200;
  long long timeout_ms = 2000;
  bool read_back = true;
  bool dry_run = false;
  bool motioncal = false;
};

// --encoding, --id, --baud, --timeout, --no-read-back, --dry-run; false after printing the usage error.
bool read_options(const cli::Args& a, SendOptions* o, int* rc) {
  std::string err;
  auto usage = [&](const std::string& m) {
    *rc = cli::fail(kSendCmd, m, 2);
    return false;
  };
  if (const std::string* v = a.value("encoding")) {
    if (*v != "magcal" && *v != "motioncal") return usage("option --encoding: '" + *v + "' is not magcal or motioncal");
    o->motioncal = *v == "motioncal";
  }
  if (const std::string* v = a.value("id")) {
    if (!dev::valid_id(*v)) return usage("option --id: '" + *v + "' is not 1 to 32 of A-Z a-z 0-9 . _ -");
    if (o->motioncal) return usage("option --id: the MotionCal packet has no calibration id");
    o->id = *v;
  }
  if (const std::string* v = a.value("baud"))
    if (!cli::to_int("baud", *v, 1, 100000000, &o->baud, &err)) return usage(err);
  if (const std::string* v = a.value("timeout"))
    if (!cli::to_int("timeout", *v, 1, 600000, &o->timeout_ms, &err)) return usage(err);
  o->read_back = !a.has("no-read-back");
  o->dry_run = a.has("dry-run");
  return true;
}

std::string hex(const unsigned char* p, std::size_t n) {
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

// The magcal exchange: the version the core picks, its fallback on a refusal.
Outcome exchange(int fd, const dev::DeviceCalibration& cal, const dev::SetPacket& first, const SendOptions& o) {
  Link link(fd, static_cast<int>(o.timeout_ms));
  const int version = dev::set_version(cal, dev::DeviceVersion::unknown);
  Outcome r = send_set(link, first, o.read_back, static_cast<int>(o.timeout_ms));
  if (r.ok) return r;
  const dev::Fallback fb = dev::fallback_after_nak(version, dev::DeviceVersion::unknown, r.code, cal.correction.order);
  if (!fb.retry_v1) return r;
  const auto again = dev::encode_set(cal, first.id, dev::protocol_version);
  if (!again.ok()) return {false, "VALUE", again.error.message};
  r = send_set(link, again.value, o.read_back, static_cast<int>(o.timeout_ms));
  r.message += "; " + fb.note;
  return r;
}

}  // namespace

int run_send(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kSendCmd, argc, argv, &a); rc >= 0) return rc;
  const std::string* cal_path = a.value("calibration");
  if (!cal_path) return cli::fail(kSendCmd, "option --calibration FILE.json is required", 2);
  const std::string* port = a.value("port");
  if (!port && !a.has("dry-run")) return cli::fail(kSendCmd, "option --port PATH is required", 2);
  SendOptions o;
  int rc = 0;
  if (!read_options(a, &o, &rc)) return rc;
  speed_t speed = B115200;
  if (!baud_constant(o.baud, &speed))
    return cli::fail(kSendCmd, "option --baud: " + std::to_string(o.baud) + " is not one of 9600 19200 38400 57600 115200 230400 460800 921600", 2);
  magcal::Calibration calibration;
  if (!cli::read_calibration(kSendCmd, *cal_path, &calibration)) return 1;
  const dev::DeviceCalibration cal = device_calibration(calibration);

  std::string bytes;
  dev::SetPacket set;
  if (o.motioncal) {
    // Adafruit's receiver answers nothing the protocol defines: sent is all we know.
    const auto mc = dev::encode_motioncal(cal, 1.0);
    if (!mc.ok()) return cli::fail(kSendCmd, *cal_path + ": " + mc.error.message);
    bytes.assign(reinterpret_cast<const char*>(mc.value.bytes.data()), mc.value.bytes.size());
    if (o.dry_run) return std::printf("%s\n", hex(mc.value.bytes.data(), mc.value.bytes.size()).c_str()) < 0;
  } else {
    const auto p = dev::encode_set(cal, o.id, dev::set_version(cal, dev::DeviceVersion::unknown));
    if (!p.ok()) return cli::fail(kSendCmd, *cal_path + ": " + p.error.message);
    set = p.value;
    if (o.dry_run) return std::fputs(set.line.c_str(), stdout) < 0;
  }

  const int fd = open_port(*port, speed);
  if (fd < 0) return cli::fail(kSendCmd, *port + ": cannot open: " + std::strerror(errno));
  Outcome r;
  if (o.motioncal) {
    r.ok = write_all(fd, bytes);
    r.message = r.ok ? "sent the 68-byte MotionCal packet (no acknowledgement in that protocol)"
                     : std::string("cannot write: ") + std::strerror(errno);
    r.code = r.ok ? "" : "WRITE";
  } else {
    r = exchange(fd, cal, set, o);
  }
  ::close(fd);
  if (r.ok) {
    std::printf("magcal send: %s: %s\n", port->c_str(), r.message.c_str());
    return 0;
  }
  std::fprintf(stderr, "magcal send: %s: %s (%s)\n", port->c_str(), r.message.c_str(), r.code.c_str());
  return 1;
}
