# irbnav_strict(<target>): the firmware-grade flags of core/ and drivers/ (docs/architecture.md): every warning is an
# error, no exceptions, no RTTI. Applied PRIVATE so that consumers (tests, tools) keep their own flags.
function(irbnav_strict target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -pedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion
                                           $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
endfunction()

# irbnav_warnings(<target>): the host-side warning set for platform/, tools/, test/ (no -fno-exceptions:
# CLI11 and the standard library's I/O are allowed to throw there).
function(irbnav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -pedantic)
endfunction()
