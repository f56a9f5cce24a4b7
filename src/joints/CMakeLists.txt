file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_joints STATIC ${sources})
target_include_directories(flexdyn_joints PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(flexdyn_joints PUBLIC flexdyn_model flexdyn_rotations PRIVATE $<BUILD_INTERFACE:flexdyn_warnings>)
