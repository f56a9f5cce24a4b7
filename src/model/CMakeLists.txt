file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_model STATIC ${sources})
target_include_directories(flexdyn_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(flexdyn_model PUBLIC flexdyn_rotations PRIVATE $<BUILD_INTERFACE:flexdyn_warnings>)
