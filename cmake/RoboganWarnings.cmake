# Warnings for the project's own targets (errors with ROBOGAN_WERROR). Third-party headers come
# in as SYSTEM includes through their imported targets, so their warnings never fail our build.
function(robogan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
  if(ROBOGAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
