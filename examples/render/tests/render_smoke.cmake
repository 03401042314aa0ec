# Runs bsn-render once and checks what a user and the paper-table script rely on.
#   -DPROGRAM=path -DOUT=file.png -DARGS=a;b;c    (--out OUT --quiet are added)
#   -DSTATS=path: tests/png_stats.cpp (bsn_render_png_stats), which decodes the pictures; needed
#     unless EXPECT_ERROR is given
#   -DEXPECT_PICTURES=N  (default 1): lines "method=..." on stdout
#   -DEXPECT_WIDTH=W -DEXPECT_HEIGHT=H  (default: from --size in ARGS, or none): the size of the
#     decoded picture
#   -DEXPECT_ERROR=text: the run must fail, print text on stderr and write no file
#   -DEXPECT_FILE=path: a file the program needs (an installed data file) must exist
#   -DMIN_CONTENT=F -DMIN_COLOURS=N: the content thresholds (defaults below)
#   -DDIFFERENT_FROM=a;b;c: a second run with these arguments (--out OUT-other.png --quiet) must
#     succeed and write a picture of OUT's size that differs from OUT in at least MIN_DIFFERING of
#     the pixels and by a mean absolute difference (over pixels and channels, in 8-bit steps) of at
#     least MIN_MEAN_DIFF (-DMIN_DIFFERING=F -DMIN_MEAN_DIFF=D, defaults below)
# Every run that succeeds: exit 0, the last line of stdout "render_s=<seconds> peak_mb=<MiB>",
# EXPECT_PICTURES lines "method=", a file OUT with a PNG signature that decodes, and content in
# each picture written (OUT, and OUT-other.png with DIFFERENT_FROM): at least MIN_CONTENT of its
# pixels not of its most frequent colour and at least MIN_COLOURS distinct colours (an all-black
# or uniform picture fails).
#
# The thresholds' defaults, from the smoke tests' real renders (64x48 pictures or panels unless
# said) with margin:
#   content: 0.708 to 0.889 measured (0.725 at 32x24)               MIN_CONTENT   0.35
#   colours: 864 to 1367 measured (466 at 32x24; a black picture 1)  MIN_COLOURS   100
#   each smooth method (phong, bspline, pn, subdiv:1) against flat in the default scene (flat
#   against itself: 0 and 0, the renders are deterministic):
#     pixels differing 0.250 to 0.253                                 MIN_DIFFERING 0.10
#     mean absolute difference 1.36 to 1.76                           MIN_MEAN_DIFF 0.5
set(defaults MIN_CONTENT 0.35 MIN_COLOURS 100 MIN_DIFFERING 0.10 MIN_MEAN_DIFF 0.5)
while(defaults)
    list(POP_FRONT defaults key value)
    if(NOT DEFINED ${key})
        set(${key} ${value})
    endif()
endwhile()

if(NOT DEFINED EXPECT_ERROR AND NOT DEFINED STATS)
    message(FATAL_ERROR "-DSTATS=<path of bsn_render_png_stats> is needed to check the picture")
endif()
if(DEFINED EXPECT_FILE AND NOT EXISTS ${EXPECT_FILE})
    message(FATAL_ERROR "missing ${EXPECT_FILE}")
endif()
file(REMOVE ${OUT})
execute_process(COMMAND ${PROGRAM} ${ARGS} --out ${OUT} --quiet
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)

if(DEFINED EXPECT_ERROR)
    if(status EQUAL 0)
        message(FATAL_ERROR "expected a failure, got exit 0:\n${out}")
    endif()
    string(FIND "${err}" "${EXPECT_ERROR}" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "stderr lacks '${EXPECT_ERROR}':\n${err}")
    endif()
    if(EXISTS ${OUT})
        message(FATAL_ERROR "a failed run wrote ${OUT}")
    endif()
    return()
endif()

if(NOT status EQUAL 0)
    message(FATAL_ERROR "bsn-render exited with ${status}:\n${out}\n${err}")
endif()
string(STRIP "${out}" out)
string(REGEX MATCH "[^\n]*$" last "${out}")
if(NOT last MATCHES "^render_s=[0-9]+\\.[0-9]+ peak_mb=[0-9]+\\.[0-9]+$")
    message(FATAL_ERROR "last line of stdout is not 'render_s=<seconds> peak_mb=<MiB>': '${last}'")
endif()
if(NOT DEFINED EXPECT_PICTURES)
    set(EXPECT_PICTURES 1)
endif()
string(REGEX MATCHALL "(^|\n)method=" pictures "${out}")
list(LENGTH pictures n)
if(NOT n EQUAL EXPECT_PICTURES)
    message(FATAL_ERROR "expected ${EXPECT_PICTURES} 'method=' lines, got ${n}:\n${out}")
endif()

# Decodes the pictures (and the second one's difference from the first) into <prefix>_<key>.
function(png_stats prefix)
    execute_process(COMMAND ${STATS} ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "${STATS} ${ARGN} exited with ${status}:\n${err}")
    endif()
    string(REGEX MATCHALL "[a-z_]+=[^\n]*" pairs "${out}")
    foreach(pair IN LISTS pairs)
        string(REGEX MATCH "^([a-z_]+)=(.*)$" _ "${pair}")
        set(${prefix}_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}" PARENT_SCOPE)
    endforeach()
endfunction()

function(check_picture file)
    if(NOT EXISTS ${file})
        message(FATAL_ERROR "no picture at ${file}")
    endif()
    file(READ ${file} signature LIMIT 8 HEX)
    if(NOT signature STREQUAL "89504e470d0a1a0a")
        message(FATAL_ERROR "${file} is not a PNG file (starts with ${signature})")
    endif()
    png_stats(png ${file})
    if(png_content LESS MIN_CONTENT OR png_colours LESS MIN_COLOURS)
        message(FATAL_ERROR "${file} has no content: ${png_content} of its pixels differ from its most frequent colour "
                            "(${png_background}; at least ${MIN_CONTENT} expected), ${png_colours} distinct colours "
                            "(at least ${MIN_COLOURS} expected)")
    endif()
    set(width ${png_width} PARENT_SCOPE)
    set(height ${png_height} PARENT_SCOPE)
endfunction()

check_picture(${OUT})
if(NOT DEFINED EXPECT_WIDTH AND ARGS MATCHES "--size;([0-9]+)x([0-9]+)")
    set(EXPECT_WIDTH ${CMAKE_MATCH_1})
    set(EXPECT_HEIGHT ${CMAKE_MATCH_2})
endif()
if(DEFINED EXPECT_WIDTH AND (NOT width EQUAL EXPECT_WIDTH OR NOT height EQUAL EXPECT_HEIGHT))
    message(FATAL_ERROR "${OUT} is ${width}x${height}, expected ${EXPECT_WIDTH}x${EXPECT_HEIGHT}")
endif()

if(DEFINED DIFFERENT_FROM)
    string(REGEX REPLACE "\\.png$" "" other ${OUT})
    set(other ${other}-other.png)
    file(REMOVE ${other})
    execute_process(COMMAND ${PROGRAM} ${DIFFERENT_FROM} --out ${other} --quiet
        RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "the second run (${DIFFERENT_FROM}) exited with ${status}:\n${out}\n${err}")
    endif()
    check_picture(${other})
    png_stats(pair ${OUT} ${other})  # fails unless the sizes are equal
    if(pair_differing LESS MIN_DIFFERING OR pair_mean_abs_diff LESS MIN_MEAN_DIFF)
        message(FATAL_ERROR "${OUT} differs too little from the picture of ${DIFFERENT_FROM}: in ${pair_differing} "
                            "of the pixels (at least ${MIN_DIFFERING} expected), by ${pair_mean_abs_diff} on average "
                            "(at least ${MIN_MEAN_DIFF} expected)")
    endif()
endif()
