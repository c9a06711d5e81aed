# DDS introspection for cellctl: discovery graph, types from the wire (TypeObject +
# TypeLookup) decoded as DynamicData, pass-through type for raw samples, SQLite bags.
# Deliberately independent of the generated cell types.
find_package(SQLite3 REQUIRED)
add_library(cell_introspection src/graph.cpp src/printer.cpp src/raw_type.cpp src/bag.cpp)
target_include_directories(cell_introspection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_introspection PUBLIC fastrtps fastcdr PRIVATE SQLite::SQLite3 cell::warnings)
add_library(cell::introspection ALIAS cell_introspection)

# cellctl is declared in services/CMakeLists.txt, after this directory; link it there
# once it exists (equivalent to adding cell::introspection to its target_link_libraries).
function(cell_link_cellctl_introspection)
  if(TARGET cellctl)
    target_sources(cellctl PRIVATE ${PROJECT_SOURCE_DIR}/services/cellctl/introspect.cpp)
    target_link_libraries(cellctl PRIVATE cell::introspection)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL cell_link_cellctl_introspection)
