# cmake -DEXE=path/to/granfem -DOUT=granfem.1 -DVERSION=x.y.z -P man_page.cmake
# Writes a man page whose sections are `granfem --help` and each subcommand's
# --help, verbatim.
set(subcommands run validate nightly init keys)

function(help_text out)
  execute_process(COMMAND ${EXE} ${ARGN} --help OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "man_page.cmake: ${EXE} ${ARGN} --help exited ${rc}")
  endif()
  # roff: a backslash is \e; a line starting with . or ' would be a request.
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

help_text(main)
set(page ".TH GRANFEM 1 \"\" \"granfem ${VERSION}\" \"User Commands\"
.SH NAME
granfem \\- explicit finite elements for granular flows of deformable grains
.SH SYNOPSIS
.B granfem
\\fISUBCOMMAND\\fR [\\fIOPTIONS\\fR]
.br
.B granfem --version
.SH DESCRIPTION
.nf
${main}.fi
")
foreach(sub ${subcommands})
  help_text(text ${sub})
  string(APPEND page ".SH \"GRANFEM ${sub}\"\n.nf\n${text}.fi\n")
endforeach()
string(APPEND page ".SH \"EXIT STATUS\"
0: done; 1: a run failed (its report.json says why); 2: bad input (the message names the JSON pointer; nothing written).
.SH FILES
.TP
.I PREFIX/share/granfem/configs
the shipped configs (paper/, default.json), schema.json (a JSON Schema of every key) and README.md (the key table).
A config inherits one of them with \\fB\"extends\": \"granfem:paper/fig6_round.json\"\\fR.
.SH ENVIRONMENT
.TP
.B GRANFEM_CONFIG_DIR
the folder of the shipped configs, instead of PREFIX/share/granfem/configs (PREFIX: the folder above granfem's bin/).
.TP
.B GRANFEM_RENDER_BACKEND
osmesa (the default) or egl: the headless OpenGL context when the config sets no render.backend.
")
file(WRITE ${OUT} "${page}")
