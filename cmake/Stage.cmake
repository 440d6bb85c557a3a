# Warnings and sanitizers apply to project targets only, never globally.
add_library(hexquant_flags INTERFACE)
target_compile_features(hexquant_flags INTERFACE cxx_std_20)
target_compile_options(hexquant_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter
  # GCC 12 reports false positives for std::string concatenation at -O2 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(HEXQUANT_WERROR)
  target_compile_options(hexquant_flags INTERFACE -Werror)
endif()
if(HEXQUANT_ASAN)
  target_compile_options(hexquant_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(hexquant_flags INTERFACE -fsanitize=address,undefined)
endif()
if(HEXQUANT_LIBFUZZER)  # coverage for libFuzzer in all project code, plus ASan/UBSan
  target_compile_options(hexquant_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer)
  target_link_options(hexquant_flags INTERFACE -fsanitize=address,undefined)
endif()

# hexquant_add_stage(<name> SOURCES ... DEPS ...): one static library per src/<name> folder,
# exported as hexquant::<name>. Headers are included as "<name>/<file>.h".
function(hexquant_add_stage name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(hexquant_${name} STATIC ${ARG_SOURCES})
  add_library(hexquant::${name} ALIAS hexquant_${name})
  target_include_directories(hexquant_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(hexquant_${name} PUBLIC ${ARG_DEPS} PRIVATE hexquant_flags)
endfunction()
