# The contract: generated Protobuf messages (mushy_proto) and the ZeroMQ wire layer (mushy_wire).
set(MUSHY_PROTO_FILE ${CMAKE_CURRENT_SOURCE_DIR}/mushy/v1/mushy.proto)
set(MUSHY_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${MUSHY_PROTO_OUT})
add_custom_command(
  OUTPUT ${MUSHY_PROTO_OUT}/mushy/v1/mushy.pb.cc ${MUSHY_PROTO_OUT}/mushy/v1/mushy.pb.h
  COMMAND protobuf::protoc --cpp_out=${MUSHY_PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${MUSHY_PROTO_FILE}
  DEPENDS ${MUSHY_PROTO_FILE} protobuf::protoc
  COMMENT "Generating the mushy.v1 contract")
add_library(mushy_proto STATIC ${MUSHY_PROTO_OUT}/mushy/v1/mushy.pb.cc)
target_include_directories(mushy_proto SYSTEM PUBLIC ${MUSHY_PROTO_OUT})
target_link_libraries(mushy_proto PUBLIC protobuf::libprotobuf)
# Generated code is not ours to make warning-free.
target_compile_options(mushy_proto PRIVATE -w)

# The contract's enums as case-key values (one naming convention for schema, orchestrator and
# services).
add_library(mushy_enum_names STATIC enum_names.cc)
target_link_libraries(mushy_enum_names PUBLIC mushy_proto)

add_subdirectory(wire)
