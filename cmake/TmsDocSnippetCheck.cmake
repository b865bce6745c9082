# Run by ctest (the tests tms_doc_snippet_*): a program shown in a document must be the file that is
# built and run, byte for byte. cmake -P this file with
#   -DTMS_DOC=<document> -DTMS_MARKER=<text in the document> -DTMS_FILE=<program> [-DTMS_WORK_DIR=<dir>]
#   [-DTMS_STYLE=markdown|comment]
# markdown (default): the first ```cpp block after TMS_MARKER (e.g. a README heading);
# comment: a program shown in a header's doc comment after TMS_MARKER: the lines that follow it,
#   indented "//     " (a blank line: "//"), up to the line "// (end of example)".
# Fails naming both files, with the differing lines where `diff` exists.
cmake_minimum_required(VERSION 3.21)  # script mode: this version's policies
include("${CMAKE_CURRENT_LIST_DIR}/TmsScriptArguments.cmake")
tms_require_arguments(TmsDocSnippetCheck.cmake TMS_DOC TMS_MARKER TMS_FILE)
if(NOT TMS_STYLE)
  set(TMS_STYLE markdown)
endif()

file(READ "${TMS_DOC}" _doc)
file(READ "${TMS_FILE}" _program)
string(FIND "${_doc}" "${TMS_MARKER}" _at)
if(_at LESS 0)
  message(FATAL_ERROR "${TMS_DOC}: '${TMS_MARKER}' not found (the program ${TMS_FILE} is to be shown after it)")
endif()
string(SUBSTRING "${_doc}" ${_at} -1 _doc)

if(TMS_STYLE STREQUAL "markdown")
  set(_open "```cpp\n")
  set(_close "\n```\n")
  string(FIND "${_doc}" "${_open}" _begin)
  if(_begin LESS 0)
    message(FATAL_ERROR "${TMS_DOC}: no ```cpp block after '${TMS_MARKER}'")
  endif()
  string(LENGTH "${_open}" _length)
  math(EXPR _begin "${_begin} + ${_length}")
  string(SUBSTRING "${_doc}" ${_begin} -1 _doc)
  string(FIND "${_doc}" "${_close}" _end)
  if(_end LESS 0)
    message(FATAL_ERROR "${TMS_DOC}: the ```cpp block after '${TMS_MARKER}' is not closed")
  endif()
  math(EXPR _end "${_end} + 1")  # keep the block's last newline
  string(SUBSTRING "${_doc}" 0 ${_end} _shown)
elseif(TMS_STYLE STREQUAL "comment")
  string(FIND "${_doc}" "\n//     " _begin)
  string(FIND "${_doc}" "\n// (end of example)" _end)
  if(_begin LESS 0 OR _end LESS _begin)
    message(FATAL_ERROR "${TMS_DOC}: no program indented '//     ' between '${TMS_MARKER}' and '// (end of example)'")
  endif()
  math(EXPR _length "${_end} - ${_begin}")
  string(SUBSTRING "${_doc}" ${_begin} ${_length} _shown)
  string(APPEND _shown "\n")  # so that the last line ends like the others
  string(REPLACE "\n//     " "\n" _shown "${_shown}")
  string(FIND "${_shown}" "\n//\n" _blank)
  while(_blank GREATER_EQUAL 0)
    string(REPLACE "\n//\n" "\n\n" _shown "${_shown}")
    string(FIND "${_shown}" "\n//\n" _blank)
  endwhile()
  string(REGEX REPLACE "\n+$" "" _shown "${_shown}")
  string(SUBSTRING "${_shown}" 1 -1 _shown)  # the newline before the first line
  string(APPEND _shown "\n")
else()
  message(FATAL_ERROR "TmsDocSnippetCheck.cmake: TMS_STYLE=${TMS_STYLE}: allowed: markdown, comment")
endif()

if(_shown STREQUAL _program)
  message(STATUS "${TMS_DOC} (after '${TMS_MARKER}') shows ${TMS_FILE} byte for byte")
  return()
endif()

if(NOT TMS_WORK_DIR)
  set(TMS_WORK_DIR "${CMAKE_CURRENT_BINARY_DIR}")
endif()
get_filename_component(_name "${TMS_FILE}" NAME)
set(_extracted "${TMS_WORK_DIR}/doc-snippet-${_name}")
file(WRITE "${_extracted}" "${_shown}")
set(_diff "")
find_program(_diff_program diff NO_CACHE)
if(_diff_program)
  execute_process(COMMAND "${_diff_program}" -u "${TMS_FILE}" "${_extracted}" OUTPUT_VARIABLE _diff ERROR_VARIABLE _diff)
endif()
message(FATAL_ERROR "${TMS_DOC} (after '${TMS_MARKER}') does not show ${TMS_FILE} as it is: make them the same "
                    "(what the document shows: ${_extracted})\n${_diff}")
