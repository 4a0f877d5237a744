# The man page pipewalker.1 and the bash completion, made from the CLI's own help at build time
# (never written by hand, so they cannot drift from the options):
#   cmake -DEXE=bin/pipewalker -DMAN=pipewalker.1 -DCOMPLETION=pipewalker -DVERSION=0.1.0 -P pipewalker_help_pages.cmake
# `pipewalker --help` lists the subcommands; each `pipewalker COMMAND --help` gives its usage,
# positionals and options (CLI11's layout: a section title "Name:", then indented lines).
cmake_minimum_required(VERSION 3.20)
foreach(v EXE MAN COMPLETION VERSION)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "pipewalker_help_pages.cmake: -D${v}=... missing")
  endif()
endforeach()

# Help text as a CMake list of lines; ';', '[' and ']' (which CMake lists treat specially) held as
# placeholders until written.
function(help_lines out)
  execute_process(COMMAND ${EXE} ${ARGN} --help OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${EXE} ${ARGN} --help exited ${rc}")
  endif()
  string(REPLACE ";" "<SEMI>" text "${text}")
  string(REPLACE "[" "<LB>" text "${text}")
  string(REPLACE "]" "<RB>" text "${text}")
  string(REPLACE "${EXE}" "pipewalker" text "${text}")
  string(REPLACE "\n" ";" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

function(plain out line)
  string(REPLACE "<SEMI>" ";" line "${line}")
  string(REPLACE "<LB>" "[" line "${line}")
  string(REPLACE "<RB>" "]" line "${line}")
  set(${out} "${line}" PARENT_SCOPE)
endfunction()

# roff: backslashes doubled, '-' as \-, a leading '.' or "'" protected.
function(roff out line)
  plain(line "${line}")
  string(REPLACE "\\" "\\e" line "${line}")
  string(REPLACE "-" "\\-" line "${line}")
  if(line MATCHES "^[.']")
    set(line "\\&${line}")
  endif()
  set(${out} "${line}" PARENT_SCOPE)
endfunction()

# The lines of one section ("Options:") of a help text, and every option word in them.
function(section lines title out_lines out_words)
  set(in OFF)
  set(body "")
  set(words "")
  foreach(line IN LISTS lines)
    if(line MATCHES "^[A-Za-z].*:$")
      set(in OFF)
      if(line STREQUAL "${title}:")
        set(in ON)
      endif()
      continue()
    endif()
    if(in AND NOT line STREQUAL "")
      list(APPEND body "${line}")
      if(line MATCHES "^  (-[^ ]+)")
        string(REPLACE "," ";" opts "${CMAKE_MATCH_1}")
        list(APPEND words ${opts})
      endif()
    endif()
  endforeach()
  set(${out_lines} "${body}" PARENT_SCOPE)
  set(${out_words} "${words}" PARENT_SCOPE)
endfunction()

help_lines(top)
list(GET top 0 summary)
string(REGEX REPLACE "^pipewalker: " "" summary "${summary}")
section("${top}" "Options" top_options top_words)
section("${top}" "Subcommands" top_commands unused)
set(commands "")
foreach(line IN LISTS top_commands)
  if(line MATCHES "^  ([a-z]+) +(.*)$")
    list(APPEND commands "${CMAKE_MATCH_1}")
    set(about_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
  endif()
endforeach()
if(NOT commands)
  message(FATAL_ERROR "no subcommands in `${EXE} --help`")
endif()

# ---- the man page ------------------------------------------------------------------------------
roff(name_line "${summary}")
set(man ".\\\" Made from `pipewalker --help` and each command's --help at build time (cmake/pipewalker_help_pages.cmake).\n")
string(APPEND man ".TH PIPEWALKER 1 \"\" \"pipewalker ${VERSION}\" \"User Commands\"\n.SH NAME\npipewalker \\- ${name_line}\n")
string(APPEND man ".SH SYNOPSIS\n.B pipewalker\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR] \\fIJOB.toml\\fR ...\n.br\n.B pipewalker\n\\fICOMMAND\\fR \\-\\-help\n")
string(APPEND man ".SH DESCRIPTION\n${name_line}.\nA job file (TOML, SI units) describes the design and the studies; every key defaults to the\n")
string(APPEND man "paper's value, and \\fBpipewalker keys\\fR lists them. Results are HDF5 files following the CF\n")
string(APPEND man "conventions that netCDF readers and xarray open (the layout: /usr/share/doc/pipewalker/HDF5_LAYOUT.md).\n")
string(APPEND man "Bad input exits with status 2 and a one-line error naming the file, key or line; a failed write exits 1.\n")
string(APPEND man ".SH OPTIONS\n.nf\n")
foreach(line IN LISTS top_options)
  roff(r "${line}")
  string(APPEND man "${r}\n")
endforeach()
string(APPEND man ".fi\n.SH COMMANDS\n")
set(completion_cases "")
foreach(cmd IN LISTS commands)
  help_lines(sub ${cmd})
  roff(about "${about_${cmd}}")
  string(APPEND man ".SS ${cmd}\n${about}\n.PP\n.nf\n")
  foreach(line IN LISTS sub)
    if(line MATCHES "^Usage: ")
      roff(r "${line}")
      string(APPEND man "${r}\n")
    endif()
  endforeach()
  foreach(title Positionals Options)
    section("${sub}" "${title}" body words)
    if(body)
      string(APPEND man "\n${title}:\n")
      foreach(line IN LISTS body)
        roff(r "${line}")
        string(APPEND man "${r}\n")
      endforeach()
    endif()
    if(title STREQUAL "Options")
      list(JOIN words " " joined)
      string(APPEND completion_cases "    ${cmd}) opts=\"${joined}\" ;;\n")
    endif()
  endforeach()
  string(APPEND man ".fi\n")
endforeach()
string(APPEND man ".SH EXAMPLES\n.nf\npipewalker speed /usr/share/doc/pipewalker/examples/paper/example1.toml\n")
string(APPEND man "pipewalker sweep table2.toml \\-o table2.h5 && pipewalker report table2.h5\n")
string(APPEND man "python3 \\-m pipewalker.plot heatmap table2.h5 \\-o table2.png\n.fi\n")
string(APPEND man ".SH SEE ALSO\nThe Python package \\fBpipewalker\\fR (import pipewalker; pipewalker.results, pipewalker.plot);\n")
string(APPEND man "the model (docs/MODEL.md of the sources) and the paper (docs/PAPER.md), installed in /usr/share/doc/pipewalker.\n")
file(WRITE "${MAN}" "${man}")

# ---- bash completion ---------------------------------------------------------------------------
list(JOIN commands " " command_words)
list(JOIN top_words " " top_joined)
file(WRITE "${COMPLETION}" "# bash completion for pipewalker, made from its --help at build time (cmake/pipewalker_help_pages.cmake).
_pipewalker() {
  local cur=\${COMP_WORDS[COMP_CWORD]} cmd= i opts
  for ((i = 1; i < COMP_CWORD; i++)); do
    case \${COMP_WORDS[i]} in -*) ;; *) cmd=\${COMP_WORDS[i]}; break ;; esac
  done
  if [[ -z \$cmd ]]; then
    COMPREPLY=(\$(compgen -W \"${command_words} ${top_joined}\" -- \"\$cur\"))
    return
  fi
  case \$cmd in
${completion_cases}    *) opts=\"\" ;;
  esac
  if [[ \$cur == -* ]]; then
    COMPREPLY=(\$(compgen -W \"\$opts\" -- \"\$cur\"))
  else
    COMPREPLY=(\$(compgen -f -- \"\$cur\"))
  fi
}
complete -o filenames -o bashdefault -F _pipewalker pipewalker
")
