#pragma once
// The thread on which a Server runs its handler (server.h): one persistent thread for all the
// requests of a serve() call, so a service sees a single thread.
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "mushy/v1/mushy.pb.h"
#include "proto/wire/progress.h"
#include "proto/wire/server.h"

namespace mushy::wire {

// Runs the handler on its own, persistent thread (a service sees one thread for all its
// requests) and wakes the serving thread through an inproc PAIR socket when a reply is ready.
class Worker {
 public:
  // `address`: the inproc PAIR endpoint the serving thread has bound.
  Worker(zmq::context_t& context, std::string address, Server::Handler handler, Progress& progress);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void submit(v1::Envelope request);
  // The reply of the last request; call once the PAIR socket said it is ready.
  v1::Envelope take_reply();

 private:
  void run();
  // The handler's reply, or the Error its exception stands for.
  v1::Envelope execute(const v1::Envelope& request);

  zmq::context_t& context_;
  std::string address_;
  Server::Handler handler_;
  Progress& progress_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<v1::Envelope> job_;
  std::optional<v1::Envelope> reply_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after everything it uses exists
};

}  // namespace mushy::wire
