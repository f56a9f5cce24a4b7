file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_io STATIC ${sources})
target_include_directories(flexdyn_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(flexdyn_io PUBLIC flexdyn_model PRIVATE $<BUILD_INTERFACE:flexdyn_warnings> yaml-cpp muparser::muparser fmt::fmt)
