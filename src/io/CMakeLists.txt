file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_io STATIC ${sources})
target_include_directories(flexdyn_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(flexdyn_io PUBLIC flexdyn_model PRIVATE flexdyn_warnings yaml-cpp muparser::muparser fmt::fmt)
