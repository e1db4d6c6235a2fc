# The ZeroMQ transport of the mushy.v1 contract: envelopes, request/reply with heartbeats,
# retries and dead-peer detection, and the child processes that host the services.
add_library(mushy_wire STATIC
  protocol.cc
  interface_kind.cc
  errors.cc
  finite_fields.cc
  progress.cc
  server.cc
  worker.cc
  client.cc
  child_process.cc
  service_args.cc
  run_keys.cc
  connection_guard.cc
  state_folder.cc
  service_main.cc)
target_link_libraries(mushy_wire PUBLIC mushy_proto PkgConfig::ZMQ Threads::Threads)
# HelloReply.software_version defaults to the project version.
target_compile_definitions(mushy_wire PRIVATE MUSHY_SOFTWARE_VERSION="${PROJECT_VERSION}")
