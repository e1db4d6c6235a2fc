// What a service handler reports while it works; read by the server's heartbeat loop.
#pragma once

#include <mutex>
#include <string>

namespace mushy::wire {

// Thread-safe: the handler writes from the worker thread, the server reads from its own.
class Progress {
 public:
  struct Snapshot {
    std::string activity;
    double fraction = 0.0;
  };

  // fraction is clamped to [0, 1]; NaN reads as 0 (it is advisory, never a reason to fail).
  void set(std::string activity, double fraction);
  void set_activity(std::string activity);
  void set_fraction(double fraction);
  void reset();
  Snapshot snapshot() const;

 private:
  mutable std::mutex mutex_;
  Snapshot state_;
};

}  // namespace mushy::wire
