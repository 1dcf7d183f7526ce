// LinkGate (what each end admits and how it frames what it sends), key
// files and session numbers (docs/wire.md, "Security").
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <clfnav/runtime/udp.hpp>

namespace clfnav::runtime {
namespace {

/// libsodium picks its implementations and opens the random source once.
void sodium_ready() {
  static const int status = sodium_init();
  if (status < 0) throw std::runtime_error("libsodium cannot be initialised");
}

/// Closes a file descriptor when it goes out of scope.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

link::Key read_key_file(const std::string& path) {
  const Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) throw std::runtime_error("key file " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error("key file " + path + ": not a regular file");
  // Owned by another user (not root), the file could be swapped under us.
  if (st.st_uid != ::geteuid() && st.st_uid != 0)
    throw std::runtime_error("key file " + path + " belongs to another user (uid " +
                             std::to_string(st.st_uid) + "); refusing to use it");
  constexpr mode_t kLoose = S_IRGRP | S_IWGRP | S_IROTH | S_IWOTH;
  if ((st.st_mode & kLoose) != 0) {
    std::array<char, 8> mode{};
    std::snprintf(mode.data(), mode.size(), "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error("key file " + path +
                             " is readable or writable by group or others (mode " + mode.data() +
                             "); refusing to use it: chmod 600 " + path);
  }
  std::string text(256, '\0');
  std::size_t n = 0;
  while (n < text.size()) {
    const ssize_t r = ::read(f.fd, text.data() + n, text.size() - n);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw std::runtime_error("key file " + path + ": " + std::strerror(errno));
    if (r == 0) break;
    n += static_cast<std::size_t>(r);
  }
  text.resize(n);
  try {
    link::Key key = link::parse_key(text);
    sodium_memzero(text.data(), text.size());
    return key;
  } catch (const std::invalid_argument& e) {
    sodium_memzero(text.data(), text.size());
    throw std::runtime_error("key file " + path + ": " + e.what() +
                             " (clfnav keygen FILE writes one)");
  }
}

void write_key_file(const std::string& path) {
  sodium_ready();
  link::Key key;
  randombytes_buf(key.bytes.data(), key.bytes.size());
  const Fd f{::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, S_IRUSR | S_IWUSR)};
  if (f.fd < 0) {
    const int e = errno;
    throw std::runtime_error(e == EEXIST ? "key file " + path + " exists; refusing to overwrite it"
                                         : "key file " + path + ": " + std::strerror(e));
  }
  std::string text = link::key_text(key) + "\n";
  sodium_memzero(key.bytes.data(), key.bytes.size());
  const bool written =
      ::fchmod(f.fd, S_IRUSR | S_IWUSR) == 0 &&
      ::write(f.fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
      ::fsync(f.fd) == 0;
  const int e = errno;
  sodium_memzero(text.data(), text.size());
  if (!written) {
    ::unlink(path.c_str());  // no half-written key left to block a retry
    throw std::runtime_error("key file " + path + ": " + std::strerror(e));
  }
}

std::uint64_t random_session() {
  sodium_ready();
  std::uint64_t s = 0;
  // Both halves nonzero: the run (high) and the challenge (low), link::Session.
  while ((s >> 32) == 0 || (s & 0xFFFFFFFFULL) == 0) randombytes_buf(&s, sizeof(s));
  return s;
}

// --- LinkGate --------------------------------------------------------------

LinkGate::LinkGate(const Endpoint& peer, LinkSecurity security, LinkWarning warn)
    : peer_(peer),
      security_(std::move(security)),
      warn_(std::move(warn)),
      session_(security_.key ? random_session() : 1, &random_session) {}

bool LinkGate::from_peer(const Endpoint& from) const noexcept {
  return from.address.sin_addr.s_addr == peer_.address.sin_addr.s_addr &&
         (security_.any_port || from.address.sin_port == peer_.address.sin_port);
}

std::string LinkGate::peer_text() const {
  if (!security_.any_port) return peer_.to_string();
  const std::string text = peer_.to_string();
  return text.substr(0, text.rfind(':')) + ":*";
}

void LinkGate::refuse(link::WireError e, std::span<const std::uint8_t> bytes,
                      const Endpoint& from) {
  counters_.refuse(e);
  const auto i = static_cast<std::size_t>(e);
  if (!warn_ || warned_[i]) return;
  const std::string sender = from.to_string();
  std::string why;
  switch (e) {
    case link::WireError::kSource:
      why = "refusing packets from " + sender + ": only the peer " + peer_text() + " may send" +
            (security_.any_port ? "" : " (--peer-any-port: from any port of its address)");
      break;
    case link::WireError::kBadVersion:
      why = bytes.size() >= 6 && bytes[4] == link::kVersionAuthenticated && bytes[5] == 0
                ? "refusing authenticated packets from " + sender +
                      ": the peer has a key and this end has none (give both ends the same "
                      "--key-file)"
                : "refusing packets of another wire-format version from " + sender;
      break;
    case link::WireError::kUnauthenticated:
      why = "refusing unauthenticated packets from " + sender +
            ": this end has a key (--key-file) and the peer has none";
      break;
    case link::WireError::kTag:
      why = "packets from " + sender +
            " fail authentication: the two ends do not have the same key (--key-file), or "
            "someone else is sending";
      break;
    case link::WireError::kStale:
      why = "refusing packets from " + sender +
            " made for another run of this end, or before its peer went silent (a restart of "
            "either end, or a replay)";
      break;
    default:
      return;  // noise and faults: counted, not a misconfiguration
  }
  warned_[i] = true;
  warn_(why);
}

template <class Packet, class Plain, class Keyed>
std::optional<Packet> LinkGate::admit(std::span<const std::uint8_t> datagram, std::size_t size,
                                      const Endpoint& from, Plain plain, Keyed keyed) {
  ++counters_.received;
  const std::span<const std::uint8_t> bytes = datagram.first(std::min(size, datagram.size()));
  link::WireError e = link::WireError::kNone;
  std::optional<Packet> p;
  if (!from_peer(from)) {
    e = link::WireError::kSource;
  } else if (size > datagram.size()) {
    e = link::WireError::kSize;
  } else if (security_.key) {
    link::SessionWords words;
    p = keyed(bytes, *security_.key, words, e);
    if (p) {
      switch (session_.admit(words, p->sequence)) {
        case link::Session::Verdict::kFresh:
          break;
        case link::Session::Verdict::kUnconfirmed:
          ++counters_.unconfirmed;
          return std::nullopt;
        case link::Session::Verdict::kStale:
          e = link::WireError::kStale;
          break;
        case link::Session::Verdict::kReplayed:
          e = link::WireError::kSequence;
          break;
      }
    }
  } else {
    p = plain(bytes, e);
    if (p && !filter_.accept(p->sequence)) e = link::WireError::kSequence;
  }
  if (e != link::WireError::kNone) {
    refuse(e, bytes, from);
    return std::nullopt;
  }
  ++counters_.accepted;
  return p;
}

std::optional<link::StatePacket> LinkGate::admit_state(std::span<const std::uint8_t> datagram,
                                                       std::size_t size, const Endpoint& from) {
  return admit<link::StatePacket>(
      datagram, size, from,
      [](auto bytes, link::WireError& e) { return link::decode_state(bytes, e); },
      [](auto bytes, const link::Key& k, link::SessionWords& w, link::WireError& e) {
        return link::decode_state(bytes, k, w, e);
      });
}

std::optional<link::CommandPacket> LinkGate::admit_command(std::span<const std::uint8_t> datagram,
                                                           std::size_t size, const Endpoint& from) {
  return admit<link::CommandPacket>(
      datagram, size, from,
      [](auto bytes, link::WireError& e) { return link::decode_command(bytes, e); },
      [](auto bytes, const link::Key& k, link::SessionWords& w, link::WireError& e) {
        return link::decode_command(bytes, k, w, e);
      });
}

void LinkGate::restart() {
  filter_.reset();
  session_ = link::Session(security_.key ? random_session() : 1, &random_session);
}

void LinkGate::peer_silent() {
  ++counters_.timeouts;
  filter_.reset();
  session_.peer_silent();
}

namespace {
template <class Packet>
std::span<const std::uint8_t> frame_into(std::span<std::uint8_t> out, const Packet& p,
                                         const LinkSecurity& security,
                                         const link::Session& session) {
  if (security.key) {
    const auto bytes = link::encode(p, *security.key, session.outgoing());
    std::copy(bytes.begin(), bytes.end(), out.begin());
    return out.first(bytes.size());
  }
  const auto bytes = link::encode(p);
  std::copy(bytes.begin(), bytes.end(), out.begin());
  return out.first(bytes.size());
}
}  // namespace

std::span<const std::uint8_t> LinkGate::frame(const link::StatePacket& p) {
  return frame_into(out_, p, security_, session_);
}

std::span<const std::uint8_t> LinkGate::frame(const link::CommandPacket& p) {
  return frame_into(out_, p, security_, session_);
}

system::LinkRecord link_record(std::string end, const LinkGate& gate, std::uint64_t sent) {
  const link::LinkCounters& counters = gate.counters();
  system::LinkRecord r;
  r.end = std::move(end);
  r.received = counters.received;
  r.accepted = counters.accepted;
  for (std::size_t i = 1; i < counters.refused.size(); ++i) {
    r.refused.emplace_back(link::to_string(static_cast<link::WireError>(i)), counters.refused[i]);
  }
  r.refused_total = counters.refused_total();
  r.timeouts = counters.timeouts;
  r.sent = sent;
  r.peer = gate.peer_text();
  r.authenticated = gate.authenticated();
  r.unconfirmed = counters.unconfirmed;
  return r;
}

}  // namespace clfnav::runtime
