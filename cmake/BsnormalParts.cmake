# bsnormal's optional parts. Each part's option is AUTO, ON or OFF:
#   AUTO  build it when everything it needs is found, else skip it with one configure message;
#   ON    build it: anything missing stops the configure with a message naming it;
#   OFF   do not build it.

# bsnormal_part(<option> <what it is> <default>): declares the option.
function(bsnormal_part option what default)
    set(${option} ${default} CACHE STRING "Build ${what}: AUTO, ON or OFF")
    set_property(CACHE ${option} PROPERTY STRINGS AUTO ON OFF)
    string(TOUPPER "${${option}}" value)
    if(NOT value MATCHES "^(AUTO|ON|OFF|TRUE|FALSE|YES|NO|1|0)$")
        message(FATAL_ERROR "${option}=${${option}}: expected AUTO, ON or OFF (or TRUE, FALSE, YES, NO, 1, 0)")
    endif()
endfunction()

# bsnormal_part_wanted(<option> <result>): whether the option asks for the part at all.
function(bsnormal_part_wanted option result)
    string(TOUPPER "${${option}}" value)
    if(value MATCHES "^(AUTO|ON|TRUE|YES|1)$")
        set(${result} TRUE PARENT_SCOPE)
    else()
        set(${result} FALSE PARENT_SCOPE)
    endif()
endfunction()

# bsnormal_part_needs(<list> <found> <description>): appends <description> to the list variable
# <list> unless <found> (a variable, such as Catch2_FOUND, or a path variable) is true.
macro(bsnormal_part_needs list found description)
    if(NOT ${found})
        list(APPEND ${list} "${description}")
    endif()
endmacro()

# bsnormal_part_resolve(<option> <what> <result> [MISSING <description>...]): after the part's
# find_package calls, decides whether it is built. MISSING lists what was not found (empty: all
# there). Sets <result> to TRUE or FALSE; stops the configure when the option is ON and something
# is missing.
function(bsnormal_part_resolve option what result)
    cmake_parse_arguments(PART "" "" "MISSING" ${ARGN})
    bsnormal_part_wanted(${option} wanted)
    if(NOT wanted)
        set(${result} FALSE PARENT_SCOPE)
        return()
    endif()
    if(NOT PART_MISSING)
        set(${result} TRUE PARENT_SCOPE)
        return()
    endif()
    list(JOIN PART_MISSING ", " missing)
    string(TOUPPER "${${option}}" value)
    if(value STREQUAL "AUTO")
        message(STATUS "bsnormal: skipping ${what}: not found: ${missing} (${option}=ON makes this an error)")
        set(${result} FALSE PARENT_SCOPE)
    else()
        message(FATAL_ERROR "bsnormal: ${option}=${${option}} but ${what} cannot be built: not found: ${missing}")
    endif()
endfunction()
