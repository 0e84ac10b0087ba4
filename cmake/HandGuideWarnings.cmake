# hg_set_warnings(target): the project's one warning policy, applied per target.
function(hg_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O3
    # (GCC bug 105329); they would break the warnings-as-errors CI build.
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(HG_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
