file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_system STATIC ${sources})
target_include_directories(flexdyn_system PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(flexdyn_system PUBLIC flexdyn_model flexdyn_elements flexdyn_joints PRIVATE $<BUILD_INTERFACE:flexdyn_warnings>)
# the worker threads of src/system/parallel.cpp
find_package(Threads REQUIRED)
target_link_libraries(flexdyn_system PUBLIC Threads::Threads)
