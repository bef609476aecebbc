# Writes the bash completion script for one CLI from cli/commands.json, so
# completion can never offer an option the CLI does not have.
#   cmake -DDEFINITION=cli/commands.json -DCLI=native|node -DOUT=magcal.bash -P cli/completion.cmake
# or include() it with those variables set.
if(CMAKE_SCRIPT_MODE_FILE)
  cmake_minimum_required(VERSION 3.19)  # string(JSON)
endif()
foreach(v DEFINITION CLI OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "completion.cmake: set -D${v}=...")
  endif()
endforeach()

file(READ "${DEFINITION}" _def)

# True (in OUT_VAR) when the entry at JSON path ... belongs to this CLI.
function(_magcal_for_cli out_var)
  string(JSON _only ERROR_VARIABLE _no GET "${_def}" ${ARGN} only)
  if(_no OR _only STREQUAL "${CLI}")
    set(${out_var} TRUE PARENT_SCOPE)
  else()
    set(${out_var} FALSE PARENT_SCOPE)
  endif()
endfunction()

# The options of one command (its own, then the global ones): names, the
# case arms completing their values.
function(_magcal_options cmd_index names_var arms_var)
  set(_names "--help")
  set(_arms "")
  foreach(_where "commands;${cmd_index};options" "global_options")
    string(JSON _n ERROR_VARIABLE _no LENGTH "${_def}" ${_where})
    if(_no OR _n EQUAL 0)
      continue()
    endif()
    math(EXPR _last "${_n} - 1")
    foreach(i RANGE ${_last})
      _magcal_for_cli(_ok ${_where} ${i})
      if(NOT _ok)
        continue()
      endif()
      string(JSON _name GET "${_def}" ${_where} ${i} name)
      string(APPEND _names " --${_name}")
      string(JSON _value ERROR_VARIABLE _novalue GET "${_def}" ${_where} ${i} value)
      if(_novalue)
        continue()  # a flag: nothing to complete after it
      endif()
      string(JSON _complete ERROR_VARIABLE _nocomplete GET "${_def}" ${_where} ${i} complete)
      string(JSON _choices ERROR_VARIABLE _nochoices GET "${_def}" ${_where} ${i} choices)
      if(NOT _nocomplete AND _complete STREQUAL "file")
        string(APPEND _arms "        --${_name}) COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n")
      elseif(NOT _nochoices)
        string(JSON _k LENGTH "${_def}" ${_where} ${i} choices)
        math(EXPR _klast "${_k} - 1")
        set(_words "")
        foreach(j RANGE ${_klast})
          string(JSON _c GET "${_def}" ${_where} ${i} choices ${j})
          string(APPEND _words " ${_c}")
        endforeach()
        string(STRIP "${_words}" _words)
        string(APPEND _arms "        --${_name}) COMPREPLY=($(compgen -W \"${_words}\" -- \"$cur\")); return ;;\n")
      else()
        string(APPEND _arms "        --${_name}) return ;;  # a free value\n")
      endif()
    endforeach()
  endforeach()
  set(${names_var} "${_names}" PARENT_SCOPE)
  set(${arms_var} "${_arms}" PARENT_SCOPE)
endfunction()

set(_commands "help")
set(_cases "")
string(JSON _ncmd LENGTH "${_def}" commands)
math(EXPR _cmdlast "${_ncmd} - 1")
foreach(c RANGE ${_cmdlast})
  _magcal_for_cli(_ok commands ${c})
  if(NOT _ok)
    continue()
  endif()
  string(JSON _cmd GET "${_def}" commands ${c} name)
  string(APPEND _commands " ${_cmd}")
  string(JSON _own ERROR_VARIABLE _noown GET "${_def}" commands ${c} own_options)
  if(NOT _noown AND _own)
    string(APPEND _cases "    ${_cmd}) opts=\"--help\" ;;\n")
    continue()
  endif()
  _magcal_options(${c} _opts _arms)
  string(JSON _operand ERROR_VARIABLE _nooperand GET "${_def}" commands ${c} operand_complete)
  string(JSON _ochoices ERROR_VARIABLE _noochoices GET "${_def}" commands ${c} operand_choices)
  set(_operands "")
  if(NOT _noochoices)
    string(JSON _k LENGTH "${_def}" commands ${c} operand_choices)
    math(EXPR _klast "${_k} - 1")
    foreach(j RANGE ${_klast})
      string(JSON _w GET "${_def}" commands ${c} operand_choices ${j})
      string(APPEND _operands " ${_w}")
    endforeach()
    string(STRIP "${_operands}" _operands)
    set(_operands "words=\"${_operands}\"; ")
  elseif(NOT _nooperand AND _operand STREQUAL "file")
    set(_operands "files=1; ")
  endif()
  string(APPEND _cases "    ${_cmd})\n      ${_operands}opts=\"${_opts}\"\n      case \"$prev\" in\n${_arms}      esac ;;\n")
endforeach()

file(WRITE "${OUT}" "# bash completion for magcal (the ${CLI} CLI), generated from cli/commands.json
# by cli/completion.cmake. Source it, or install it as
# /usr/share/bash-completion/completions/magcal.
_magcal() {
  local cur=\${COMP_WORDS[COMP_CWORD]} prev=\${COMP_WORDS[COMP_CWORD-1]}
  local opts='' words='' files=0
  COMPREPLY=()
  if [ \"$COMP_CWORD\" -eq 1 ]; then
    COMPREPLY=($(compgen -W \"${_commands}\" -- \"$cur\"))
    return
  fi
  case \"\${COMP_WORDS[1]}\" in
    help) COMPREPLY=($(compgen -W \"${_commands}\" -- \"$cur\")); return ;;
${_cases}    *) return ;;
  esac
  if [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))
  elif [ -n \"$words\" ]; then
    COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))
  elif [ \"$files\" = 1 ]; then
    COMPREPLY=($(compgen -f -- \"$cur\"))
  fi
}
complete -o filenames -F _magcal magcal
")
