# The README's options tables, generated from the program's own --help.
#
#   cmake -DPROGRAM=build/bin/semanticmesh -DREADME=README.md -DMODE=check|update \
#         -P cmake/ReadmeOptions.cmake
#
# For every block in README between
#   <!-- options: CMD -->
#   <!-- /options -->
# it runs `PROGRAM CMD --help` and turns the CLI11 help's "Positionals:" and "Options:"
# sections into a Markdown table (option | description), the option cell as CLI11 prints
# it: name, type, allowed values {..}, =default, REQUIRED. -h,--help is left out (every
# command has it). MODE=update rewrites the blocks in place; MODE=check fails, naming the
# command and the first line that differs, when the README is not what update would write.
# The check is the ctest Readme.OptionsTablesMatchHelp (tests/CMakeLists.txt).
#
# CLI11 (2.1) prints an option as "  NAME" padded to column 30, then its description; a
# NAME of 28 characters or more is alone on its line and the description follows on the
# next, indented by 30 spaces (as is each further line of a description).

cmake_minimum_required(VERSION 3.25)

foreach(var PROGRAM README MODE)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "ReadmeOptions: -D${var}=... is required\n"
                        "usage: cmake -DPROGRAM=<semanticmesh> -DREADME=<README.md> "
                        "-DMODE=check|update -P cmake/ReadmeOptions.cmake")
  endif()
endforeach()
if(NOT MODE MATCHES "^(check|update)$")
  message(FATAL_ERROR "ReadmeOptions: MODE must be check or update, not '${MODE}'")
endif()
if(NOT EXISTS "${README}")
  message(FATAL_ERROR "ReadmeOptions: ${README} does not exist")
endif()

set(update_command
    "cmake -DPROGRAM=${PROGRAM} -DREADME=${README} -DMODE=update -P ${CMAKE_CURRENT_LIST_FILE}")

# Text goes through CMake lists below, which split on ';' and treat '[' ']' and '\' specially:
# those characters travel as placeholders and come back only when the file is written.
function(_ro_escape out text)
  string(REPLACE "\\" "@ROslash@" text "${text}")
  string(REPLACE ";" "@ROsemi@" text "${text}")
  string(REPLACE "[" "@ROopen@" text "${text}")
  string(REPLACE "]" "@ROclose@" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

function(_ro_unescape out text)
  string(REPLACE "@ROsemi@" ";" text "${text}")
  string(REPLACE "@ROopen@" "[" text "${text}")
  string(REPLACE "@ROclose@" "]" text "${text}")
  string(REPLACE "@ROslash@" "\\" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

# Markdown for a table cell: outside `code spans`, characters Markdown would read as
# emphasis, HTML or a cell border are escaped; inside them only the cell border.
function(_ro_markdown out text)
  string(REPLACE "`" ";" pieces "${text}")
  set(result "")
  set(in_code FALSE)
  set(first TRUE)
  foreach(piece IN LISTS pieces)
    if(NOT first)
      string(APPEND result "`")
    endif()
    set(first FALSE)
    if(NOT in_code)
      string(REPLACE "@ROslash@" "@ROslash@@ROslash@" piece "${piece}")
      string(REPLACE "*" "@ROslash@*" piece "${piece}")
      string(REPLACE "_" "@ROslash@_" piece "${piece}")
      string(REPLACE "&" "&amp@ROsemi@" piece "${piece}")
      string(REPLACE "<" "&lt@ROsemi@" piece "${piece}")
      string(REPLACE ">" "&gt@ROsemi@" piece "${piece}")
    endif()
    string(REPLACE "|" "@ROslash@|" piece "${piece}")
    string(APPEND result "${piece}")
    if(in_code)
      set(in_code FALSE)
    else()
      set(in_code TRUE)
    endif()
  endforeach()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# The table for one command, as a list of (escaped) lines.
function(_ro_table out command)
  execute_process(
    COMMAND "${PROGRAM}" ${command} --help
    RESULT_VARIABLE rc
    OUTPUT_VARIABLE help
    ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ReadmeOptions: `${PROGRAM} ${command} --help` failed (exit ${rc}): ${err}")
  endif()
  _ro_escape(help "${help}")
  string(REPLACE "\n" ";" help_lines "${help}")

  set(names "")
  set(descriptions "")
  set(section "")
  set(count 0)
  foreach(line IN LISTS help_lines)
    if(line MATCHES "^(Positionals|Options):$")
      set(section "${CMAKE_MATCH_1}")
      continue()
    endif()
    if(line MATCHES "^[^ ]" OR line STREQUAL "")
      set(section "")  # a new section, the usage line, the footer, or the blank between
      continue()
    endif()
    if(section STREQUAL "")
      continue()
    endif()
    if(line MATCHES "^                              [^ ]")
      # A description, or the next line of one, under the option above.
      if(count EQUAL 0)
        message(FATAL_ERROR "ReadmeOptions: `${command} --help`: a description without an option: '${line}'")
      endif()
      string(SUBSTRING "${line}" 30 -1 text)
      math(EXPR last "${count} - 1")
      list(GET descriptions ${last} previous)
      if(NOT previous STREQUAL "@ROnone@")
        set(text "${previous} ${text}")
      endif()
      list(REMOVE_AT descriptions ${last})
      list(APPEND descriptions "${text}")
      continue()
    endif()
    if(NOT line MATCHES "^  [^ ]")
      message(FATAL_ERROR "ReadmeOptions: `${command} --help`: cannot read the line '${line}'")
    endif()
    string(LENGTH "${line}" length)
    set(name "")
    set(text "@ROnone@")
    if(length GREATER 30)
      string(SUBSTRING "${line}" 29 2 gap)
      if(gap MATCHES "^ [^ ]")
        string(SUBSTRING "${line}" 2 27 name)
        string(SUBSTRING "${line}" 30 -1 text)
      endif()
    endif()
    if(name STREQUAL "")
      string(SUBSTRING "${line}" 2 -1 name)  # alone on its line
    endif()
    string(STRIP "${name}" name)
    list(APPEND names "${name}")
    list(APPEND descriptions "${text}")
    math(EXPR count "${count} + 1")
  endforeach()

  set(rows "| option | description |" "|---|---|")
  set(kept 0)
  if(count GREATER 0)
    math(EXPR last "${count} - 1")
    foreach(i RANGE ${last})
      list(GET names ${i} name)
      list(GET descriptions ${i} text)
      if(name STREQUAL "-h,--help")
        continue()
      endif()
      if(text STREQUAL "@ROnone@")
        set(text "")
      endif()
      string(REPLACE "|" "@ROslash@|" name "${name}")
      _ro_markdown(text "${text}")
      list(APPEND rows "| `${name}` | ${text} |")
      math(EXPR kept "${kept} + 1")
    endforeach()
  endif()
  if(kept EQUAL 0)
    message(FATAL_ERROR "ReadmeOptions: `${PROGRAM} ${command} --help` lists no options: is ${command} a command?")
  endif()
  set(${out} "${rows}" PARENT_SCOPE)
endfunction()

file(READ "${README}" readme)
_ro_escape(readme "${readme}")
string(REPLACE "\n" ";" readme_lines "${readme}")
list(LENGTH readme_lines line_count)

set(result "")        # the README as update writes it
set(blocks 0)
set(command "")       # inside a block: its command
set(old_block "")     # inside a block: its lines now
set(line_number 0)
set(block_start 0)
set(first_line TRUE)
macro(_ro_emit text)
  if(first_line)
    set(first_line FALSE)
  else()
    string(APPEND result "\n")
  endif()
  string(APPEND result "${text}")
endmacro()
foreach(line IN LISTS readme_lines)
  math(EXPR line_number "${line_number} + 1")
  if(command STREQUAL "")
    _ro_emit("${line}")
    if(line MATCHES "^<!-- options: ([A-Za-z0-9_-]+) -->$")
      set(command "${CMAKE_MATCH_1}")
      set(old_block "")
      set(block_start ${line_number})
    elseif(line MATCHES "^<!-- /options -->$")
      message(FATAL_ERROR "ReadmeOptions: ${README}:${line_number}: <!-- /options --> without a block open")
    endif()
    continue()
  endif()
  if(NOT line MATCHES "^<!-- /options -->$")
    if(line MATCHES "^<!-- options: ")
      message(FATAL_ERROR "ReadmeOptions: ${README}:${line_number}: a block opens inside the block of '${command}' (line ${block_start}): close it with <!-- /options -->")
    endif()
    list(APPEND old_block "${line}@ROeol@")  # the marker keeps empty lines in the list
    continue()
  endif()

  # The end of a block: the generated table, then the end marker.
  _ro_table(rows "${command}")
  set(new_block "")
  foreach(row IN LISTS rows)
    _ro_emit("${row}")
    list(APPEND new_block "${row}@ROeol@")
  endforeach()
  _ro_emit("${line}")
  math(EXPR blocks "${blocks} + 1")

  if(MODE STREQUAL "check" AND NOT old_block STREQUAL new_block)
    list(LENGTH old_block old_count)
    list(LENGTH new_block new_count)
    set(i 0)
    set(where "")
    while(where STREQUAL "")
      if(i LESS old_count)
        list(GET old_block ${i} old_row)
      else()
        set(old_row "(nothing: the README's table ends here)")
      endif()
      if(i LESS new_count)
        list(GET new_block ${i} new_row)
      else()
        set(new_row "(nothing: the help has no more options)")
      endif()
      if(NOT old_row STREQUAL new_row)
        math(EXPR readme_line "${block_start} + ${i} + 1")
        set(where "${readme_line}")
      endif()
      math(EXPR i "${i} + 1")
    endwhile()
    string(REPLACE "@ROeol@" "" old_row "${old_row}")
    string(REPLACE "@ROeol@" "" new_row "${new_row}")
    _ro_unescape(old_row "${old_row}")
    _ro_unescape(new_row "${new_row}")
    message(FATAL_ERROR
      "ReadmeOptions: the options table of `${command}` in ${README} differs from "
      "`semanticmesh ${command} --help`; first differing line, ${README}:${where}:\n"
      "  README: ${old_row}\n"
      "  --help: ${new_row}\n"
      "The tables are generated, not written by hand: regenerate them with\n"
      "  ${update_command}")
  endif()
  set(command "")
endforeach()

if(NOT command STREQUAL "")
  message(FATAL_ERROR "ReadmeOptions: ${README}:${block_start}: the block of '${command}' is not closed with <!-- /options -->")
endif()
if(blocks EQUAL 0)
  message(FATAL_ERROR "ReadmeOptions: ${README} has no <!-- options: CMD --> block")
endif()

if(MODE STREQUAL "check")
  message(STATUS "ReadmeOptions: the ${blocks} options tables of ${README} match --help")
  return()
endif()

_ro_unescape(result "${result}")
file(READ "${README}" before)
if(result STREQUAL before)
  message(STATUS "ReadmeOptions: the ${blocks} options tables of ${README} were up to date")
else()
  file(WRITE "${README}" "${result}")
  message(STATUS "ReadmeOptions: rewrote the ${blocks} options tables of ${README}")
endif()
