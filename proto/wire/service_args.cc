#include "proto/wire/service_args.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <charconv>
#include <csignal>
#include <cstdlib>
#include <stdexcept>

namespace mushy::wire {

namespace {

constexpr std::string_view kAllowed =
    "--bind ENDPOINT, --heartbeat-ms N, --max-message-mb N, --exit-with-parent, --help";

long long parse_integer(std::string_view flag, std::string_view text, long long lo, long long hi) {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi) {
    throw std::invalid_argument(std::string(flag) + " takes an integer in [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "], got '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace

ServerOptions ServiceArgs::server_options() const {
  ServerOptions options;
  options.heartbeat_interval = heartbeat_interval;
  options.max_message_bytes = max_message_bytes;
  return options;
}

std::string service_usage(std::string_view program) {
  return "usage: " + std::string(program) +
         " [--bind ENDPOINT] [--heartbeat-ms N] [--max-message-mb N] [--exit-with-parent] "
         "[--help]\n"
         "  --bind ENDPOINT     ZeroMQ endpoint to listen on (default tcp://127.0.0.1:*; the\n"
         "                      resolved one is printed as 'MUSHY_ENDPOINT <endpoint>')\n"
         "  --heartbeat-ms N    heartbeat interval while serving a request, ms (default 500)\n"
         "  --max-message-mb N  largest message accepted or sent, MiB (default 256)\n"
         "  --exit-with-parent  end when the process that started this one dies\n"
         "  --help              print this and exit\n";
}

void ServiceArgs::apply_parent_death_signal() const {
  if (!exit_with_parent) return;
  const pid_t parent = getppid();
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) std::_Exit(0);  // the parent died before the request took effect
}

ServiceArgs parse_service_args(int argc, char** argv) {
  ServiceArgs args;
  for (int i = 1; i < argc; ++i) {
    std::string_view token = argv[i];
    std::string_view flag = token;
    std::string_view value;
    bool has_value = false;
    if (token.rfind("--", 0) == 0) {
      if (const auto eq = token.find('='); eq != std::string_view::npos) {
        flag = token.substr(0, eq);
        value = token.substr(eq + 1);
        has_value = true;
      }
    } else {
      throw std::invalid_argument("unexpected argument '" + std::string(token) +
                                  "'; allowed: " + std::string(kAllowed));
    }
    auto take_value = [&]() -> std::string_view {
      if (has_value) return value;
      if (i + 1 >= argc) {
        throw std::invalid_argument(std::string(flag) +
                                    " needs a value; allowed: " + std::string(kAllowed));
      }
      return argv[++i];
    };
    if (flag == "--help") {
      if (has_value) throw std::invalid_argument("--help takes no value");
      args.help = true;
    } else if (flag == "--bind") {
      args.bind = std::string(take_value());
      if (args.bind.empty()) {
        throw std::invalid_argument("--bind needs an endpoint such as tcp://127.0.0.1:*");
      }
    } else if (flag == "--heartbeat-ms") {
      args.heartbeat_interval =
          std::chrono::milliseconds{parse_integer(flag, take_value(), 1, 600000)};
    } else if (flag == "--exit-with-parent") {
      if (has_value) throw std::invalid_argument("--exit-with-parent takes no value");
      args.exit_with_parent = true;
    } else if (flag == "--max-message-mb") {
      args.max_message_bytes = static_cast<std::size_t>(parse_integer(flag, take_value(), 1, 65536))
                               << 20;
    } else {
      throw std::invalid_argument("unknown flag '" + std::string(flag) +
                                  "'; allowed: " + std::string(kAllowed));
    }
  }
  return args;
}

}  // namespace mushy::wire
