# One layering rule, run by ctest (see CMakeLists.txt here): compiles a
# one-line source that includes HEADER with the command that compiles SOURCE,
# a file of the layer under test, as compile_commands.json has it, and asserts
# EXPECT: "rejects" (the compile fails and the compiler names HEADER as missing
# or forbidden) or "allows" (it compiles).
#   cmake -DCOMPILE_COMMANDS=... -DSOURCE=... -DHEADER=... -DEXPECT=... -DPROBE_DIR=... -P check_include.cmake
foreach(var COMPILE_COMMANDS SOURCE HEADER EXPECT PROBE_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_include.cmake: -D${var}=... missing")
  endif()
endforeach()

file(READ ${COMPILE_COMMANDS} db)
string(JSON n LENGTH "${db}")
math(EXPR last "${n} - 1")
set(command "")
foreach(i RANGE ${last})
  string(JSON file GET "${db}" ${i} file)
  if(file STREQUAL SOURCE)
    string(JSON command GET "${db}" ${i} command)
    string(JSON directory GET "${db}" ${i} directory)
    break()
  endif()
endforeach()
if(command STREQUAL "")
  message(FATAL_ERROR "${SOURCE} is not in ${COMPILE_COMMANDS}: name another file of the layer in tests/layers/CMakeLists.txt")
endif()
# "... -o OBJECT -c SOURCE" -> "... -fsyntax-only PROBE"
string(REGEX REPLACE " -o [^ ]+ -c [^ ]+$" "" command "${command}")
separate_arguments(args UNIX_COMMAND "${command}")

# Project headers are named from the root with quotes, libraries' with <>. The
# probe sits in the build tree, where no "solver/..." lies beside it.
if(HEADER MATCHES "^(frame|solver|render|pipelines)/")
  set(line "#include \"${HEADER}\"")
else()
  set(line "#include <${HEADER}>")
endif()
string(MAKE_C_IDENTIFIER "${HEADER}" id)
get_filename_component(layer_file ${SOURCE} NAME_WE)
set(probe ${PROBE_DIR}/${layer_file}_${EXPECT}_${id}.cpp)
file(WRITE ${probe} "${line}\n")
execute_process(COMMAND ${args} -fsyntax-only ${probe}
  WORKING_DIRECTORY ${directory} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)

if(EXPECT STREQUAL "allows")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${line} must compile in the layer of ${SOURCE}, but:\n${out}")
  endif()
  message(STATUS "${line}: compiles, as it must")
elseif(EXPECT STREQUAL "rejects")
  # The header itself must be out of reach, not something it includes.
  string(FIND "${out}" "${HEADER}: No such file or directory" missing)
  string(FIND "${out}" "<${HEADER}> is forbidden in this layer" forbidden)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${line} compiles in the layer of ${SOURCE}: the layer's include path lets it in (docs/ARCHITECTURE.md, Layers)")
  elseif(missing EQUAL -1 AND forbidden EQUAL -1)
    message(FATAL_ERROR "${line} failed to compile, but not because the header is out of reach:\n${out}")
  endif()
  message(STATUS "${line}: refused, as it must be")
else()
  message(FATAL_ERROR "EXPECT=${EXPECT}: allows or rejects")
endif()
