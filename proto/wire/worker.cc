#include "proto/wire/worker.h"

#include <exception>

#include "proto/wire/errors.h"
#include "proto/wire/protocol.h"

namespace mushy::wire {

Worker::Worker(zmq::context_t& context, std::string address, Server::Handler handler,
               Progress& progress)
    : context_(context),
      address_(std::move(address)),
      handler_(std::move(handler)),
      progress_(progress),
      thread_([this] { run(); }) {}

Worker::~Worker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Worker::submit(v1::Envelope request) {
  {
    std::lock_guard lock(mutex_);
    job_ = std::move(request);
  }
  wake_.notify_all();
}

v1::Envelope Worker::take_reply() {
  std::lock_guard lock(mutex_);
  v1::Envelope reply = std::move(*reply_);
  reply_.reset();
  return reply;
}

void Worker::run() {
  zmq::socket_t done(context_, zmq::socket_type::pair);
  done.set(zmq::sockopt::linger, 0);
  done.connect(address_);
  while (true) {
    v1::Envelope request;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
      if (stop_) return;
      request = std::move(*job_);
      job_.reset();
    }
    v1::Envelope reply = execute(request);
    {
      std::lock_guard lock(mutex_);
      reply_ = std::move(reply);
    }
    done.send(zmq::message_t(), zmq::send_flags::none);
  }
}

v1::Envelope Worker::execute(const v1::Envelope& request) {
  try {
    v1::Envelope reply = handler_(request, progress_);
    if (reply.payload_case() == v1::Envelope::PAYLOAD_NOT_SET) {
      return make_error(v1::ERROR_CODE_INTERNAL,
                        "the handler returned no payload for '" + payload_name(request) + "'");
    }
    return reply;
  } catch (const ServiceError& e) {
    return make_error(e.code(), e.what());
  } catch (const std::exception& e) {
    return make_error(v1::ERROR_CODE_INTERNAL, e.what());
  } catch (...) {
    return make_error(v1::ERROR_CODE_INTERNAL,
                      "unknown exception while serving '" + payload_name(request) + "'");
  }
}

}  // namespace mushy::wire
