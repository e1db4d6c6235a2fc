#pragma once
// Deliberate failures, for the tests that prove a dying or silent service is handled:
//   MUSHY_FAULT=<request>:<increment>:<action>     e.g. MUSHY_FAULT=dem_advance:3:kill
// action: abort (SIGABRT), kill (SIGKILL), exit (status 3), hang (SIGSTOP: silent, no
// heartbeats). Unset (the normal case), it does nothing.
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
  const auto a = s.find(':'), b = s.rfind(':');
  if (a == std::string::npos || b == a) return;
  if (s.substr(0, a) != request) return;
  if (std::strtoul(s.c_str() + a + 1, nullptr, 10) != increment) return;
  const std::string action = s.substr(b + 1);
  if (action == "abort") std::abort();
  if (action == "kill") std::raise(SIGKILL);
  if (action == "exit") std::_Exit(3);
  if (action == "hang") std::raise(SIGSTOP);
}

}  // namespace mushy
