file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_rotations STATIC ${sources})
target_include_directories(flexdyn_rotations PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(flexdyn_rotations PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:flexdyn_warnings>)
