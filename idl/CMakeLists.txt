# C++ types generated from the IDL at build time, with type objects so that DDS tools
# (and cellctl) can read the types from the wire. Never committed.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(CELL_IDL_FILES ${CMAKE_CURRENT_SOURCE_DIR}/cell.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/cell/msg)
set(gen_sources)
set(gen_headers)
foreach(idl ${CELL_IDL_FILES})
  get_filename_component(name ${idl} NAME_WE)
  set(outs ${gen_dir}/${name}.cxx ${gen_dir}/${name}.h
           ${gen_dir}/${name}PubSubTypes.cxx ${gen_dir}/${name}PubSubTypes.h
           ${gen_dir}/${name}TypeObject.cxx ${gen_dir}/${name}TypeObject.h)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    # -cs: case-sensitive IDL, so that a member `header` of type `Header` is legal.
    COMMAND ${FASTDDSGEN} -cs -typeobject -replace -d ${gen_dir} ${idl}
    DEPENDS ${idl}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${outs})
  list(APPEND gen_headers ${gen_dir}/${name}.h ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}TypeObject.h)
endforeach()

add_library(cell_msgs STATIC ${gen_sources})
target_include_directories(cell_msgs SYSTEM PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<BUILD_INTERFACE:${gen_dir}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cell/msg>)
target_link_libraries(cell_msgs PUBLIC fastrtps fastcdr)
set_target_properties(cell_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(cell_msgs PUBLIC cxx_std_17)
add_library(cell::msgs ALIAS cell_msgs)

# installed as in the build tree: cell/msg/cell.h, found as "cell.h" too
install(FILES ${gen_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cell/msg)
