#include "proto/wire/service_args.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <charconv>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <stdexcept>

namespace mushy::wire {

namespace {

constexpr std::string_view kAllowed =
    "--bind ENDPOINT, --heartbeat-ms N, --max-message-mb N, --exit-with-parent, --keys FILE, "
    "--keys-stdin, --insecure, --state-dir DIR, --help";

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

bool is_local_endpoint(std::string_view e) {
  if (e.rfind("ipc://", 0) == 0 || e.rfind("inproc://", 0) == 0) return true;
  if (e.rfind("tcp://", 0) != 0) return false;
  const std::string_view address = e.substr(6);
  const auto colon = address.rfind(':');
  if (colon == std::string_view::npos) return false;
  const std::string_view host = address.substr(0, colon);
  if (host == "localhost" || host == "[::1]") return true;
  // 127.a.b.c, four decimal numbers: a name that merely starts with "127." is not loopback.
  int parts = 0;
  std::size_t start = 0;
  while (start <= host.size()) {
    const std::size_t end = std::min(host.find('.', start), host.size());
    const std::string_view part = host.substr(start, end - start);
    int value = -1;
    const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || p != part.data() + part.size() || value > 255)
      return false;
    if (parts == 0 && value != 127) return false;
    ++parts;
    start = end + 1;
  }
  return parts == 4;
}

ServerOptions ServiceArgs::server_options() const {
  ServerOptions options;
  options.heartbeat_interval = heartbeat_interval;
  options.max_message_bytes = max_message_bytes;
  options.keys = keys;
  return options;
}

void ServiceArgs::load_keys() {
  if (!keys_file.empty()) {
    keys = read_service_keys(keys_file);
  } else if (keys_stdin) {
    std::string text;
    char c = 0;
    while (text.size() <= 4096 && std::cin.get(c)) text += c;
    if (text.size() > 4096) throw std::invalid_argument("--keys-stdin: over 4 KiB on stdin");
    keys = parse_service_keys(text, "--keys-stdin");
  }
}

StateFolder ServiceArgs::state_folder() const {
  if (state_dir.empty()) return {};
  std::error_code ec;
  if (!std::filesystem::is_directory(state_dir, ec))
    throw std::invalid_argument("--state-dir '" + state_dir + "' is not a directory");
  return StateFolder(std::filesystem::absolute(state_dir));
}

std::string service_usage(std::string_view program) {
  return "usage: " + std::string(program) +
         " (--keys FILE | --keys-stdin | --insecure) [--bind ENDPOINT] [--heartbeat-ms N]\n"
         "       [--max-message-mb N] [--exit-with-parent] [--state-dir DIR] [--help]\n"
         "  --bind ENDPOINT     ZeroMQ endpoint to listen on (default tcp://127.0.0.1:*; the\n"
         "                      resolved one is printed as 'MUSHY_ENDPOINT <endpoint>')\n"
         "  --heartbeat-ms N    heartbeat interval while serving a request, ms (default 500)\n"
         "  --max-message-mb N  largest message accepted or sent, MiB (default 256)\n"
         "  --exit-with-parent  end when the process that started this one dies\n"
         "  --keys FILE         CURVE keys (`mushy keygen` makes them): only the client holding\n"
         "                      the matching client keys may connect\n"
         "  --keys-stdin        the same keys, read from standard input\n"
         "  --insecure          no keys: anyone reaching the endpoint can command this service;\n"
         "                      only with a loopback, ipc:// or inproc:// endpoint\n"
         "  --state-dir DIR     the folder state files are named in (none: no state files)\n"
         "  one of --keys, --keys-stdin, --insecure is required\n"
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
    } else if (flag == "--keys") {
      args.keys_file = std::string(take_value());
      if (args.keys_file.empty()) throw std::invalid_argument("--keys needs a key file");
    } else if (flag == "--keys-stdin" || flag == "--insecure") {
      if (has_value) throw std::invalid_argument(std::string(flag) + " takes no value");
      (flag == "--insecure" ? args.insecure : args.keys_stdin) = true;
    } else if (flag == "--state-dir") {
      args.state_dir = std::string(take_value());
      if (args.state_dir.empty()) throw std::invalid_argument("--state-dir needs a folder");
    } else {
      throw std::invalid_argument("unknown flag '" + std::string(flag) +
                                  "'; allowed: " + std::string(kAllowed));
    }
  }
  if (args.help) return args;
  const int key_flags = int(!args.keys_file.empty()) + int(args.keys_stdin) + int(args.insecure);
  if (key_flags != 1)
    throw std::invalid_argument(
        std::string(key_flags == 0 ? "no keys given" : "more than one key flag given") +
        ": give exactly one of --keys FILE (make one with `mushy keygen DIR`), --keys-stdin, or "
        "--insecure (anyone reaching the endpoint can command the service)");
  if (args.insecure && !is_local_endpoint(args.bind))
    throw std::invalid_argument("--insecure with --bind " + args.bind +
                                ": an unauthenticated service may listen only on a loopback "
                                "(tcp://127.0.0.1:...), ipc:// or inproc:// endpoint; give it "
                                "--keys FILE to listen where others can reach it");
  return args;
}

}  // namespace mushy::wire
