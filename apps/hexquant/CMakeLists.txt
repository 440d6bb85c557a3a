add_executable(hexquant main.cpp)
target_link_libraries(hexquant PRIVATE hexquant::cli hexquant_flags)
