# The wire and profile schemas, compiled once into mimic_proto.
set(MIMIC_PROTOS
  ${CMAKE_CURRENT_SOURCE_DIR}/mimic/wire.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/mimic/profile.proto)
set(MIMIC_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${MIMIC_PROTO_OUT}/proto/mimic)
set(MIMIC_PROTO_SRCS)
set(MIMIC_PROTO_HDRS)
foreach(proto ${MIMIC_PROTOS})
  get_filename_component(stem ${proto} NAME_WE)
  set(src ${MIMIC_PROTO_OUT}/proto/mimic/${stem}.pb.cc)
  set(hdr ${MIMIC_PROTO_OUT}/proto/mimic/${stem}.pb.h)
  add_custom_command(
    OUTPUT ${src} ${hdr}
    COMMAND protobuf::protoc
      --proto_path=${PROJECT_SOURCE_DIR}
      --cpp_out=${MIMIC_PROTO_OUT}
      ${proto}
    DEPENDS ${proto} protobuf::protoc
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
  list(APPEND MIMIC_PROTO_SRCS ${src})
  list(APPEND MIMIC_PROTO_HDRS ${hdr})
endforeach()

add_library(mimic_proto STATIC ${MIMIC_PROTO_SRCS} ${MIMIC_PROTO_HDRS})
# Generated code is not ours to warn about.
target_compile_options(mimic_proto PRIVATE -w)
target_include_directories(mimic_proto PUBLIC ${MIMIC_PROTO_OUT})
target_link_libraries(mimic_proto PUBLIC protobuf::libprotobuf)
