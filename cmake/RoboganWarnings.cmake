# Warnings for the project's own targets, as errors. Third-party headers come in as SYSTEM
# includes through their imported targets, so their warnings do not fail our build.
function(robogan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Werror)
endfunction()
