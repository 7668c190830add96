add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE reactdem_dem)
reactdem_warnings(bench_dem)
