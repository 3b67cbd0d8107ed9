# Warnings for project code only; third-party headers come in as SYSTEM.
function(aerondt_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
    -Wno-missing-field-initializers)
  if(AERONDT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
