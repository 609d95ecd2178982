# The walk engine: Eigen only. It knows nothing of Bullet and could drive a real COMAN.
add_library(cpgwalk_engine INTERFACE)
target_include_directories(cpgwalk_engine INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cpgwalk_engine INTERFACE Eigen3::Eigen)
