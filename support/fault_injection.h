#pragma once
// Deliberate failures, for the tests that prove a dying or silent service is handled:
//   MUSHY_FAULT=<request>:<increment>:<action>[:<nth>]   e.g. MUSHY_FAULT=dem_advance:3:kill
// action: abort (SIGABRT), kill (SIGKILL), exit (status 3), hang (SIGSTOP: silent, no
// heartbeats). nth (default 1): fire on the nth request for that increment (an implicit
// coupling's iterates repeat it). Unset (the normal case), it does nothing.
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

namespace mushy {

inline void maybe_inject_fault(std::string_view request, std::uint32_t increment) {
  const char* spec = std::getenv("MUSHY_FAULT");
  if (!spec) return;
  const std::string s(spec);
  const auto a = s.find(':');
  if (a == std::string::npos) return;
  const auto b = s.find(':', a + 1);
  if (b == std::string::npos) return;
  if (s.substr(0, a) != request) return;
  if (std::strtoul(s.c_str() + a + 1, nullptr, 10) != increment) return;
  const auto c = s.find(':', b + 1);
  const std::string action = s.substr(b + 1, c == std::string::npos ? c : c - b - 1);
  const unsigned long nth =
      c == std::string::npos ? 1 : std::strtoul(s.c_str() + c + 1, nullptr, 10);
  static unsigned long seen = 0;  // requests for this increment so far (one fault per process)
  if (++seen != nth) return;
  if (action == "abort") std::abort();
  if (action == "kill") std::raise(SIGKILL);
  if (action == "exit") std::_Exit(3);
  if (action == "hang") std::raise(SIGSTOP);
}

}  // namespace mushy
