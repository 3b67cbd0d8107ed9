cmake_minimum_required(VERSION 3.22)
# cmake -DAERONDT=.. -DSOURCE_DIR=.. -DWORK_DIR=.. -DDOCS="a.md;b.md" -P check_snippets.cmake
#
# Extracts every fenced ```xml block of each document and validates it with
# `aerondt validate`. A block whose root is <Mission> is validated as it is;
# any other block (a <Targets>, <Guards> or <Procedure> fragment, a step) is
# placed into a minimal mission around it (with the plant's map when it
# extracts targets, <Extract>). Blocks are written into a copy of
# missions/ (WORK_DIR/missions), so relative paths resolve as they would for
# a mission file there. Fails naming the document, the block's first line and
# aerondt's diagnostics.
foreach(v AERONDT SOURCE_DIR WORK_DIR DOCS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_snippets.cmake: -D${v}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK_DIR})
file(COPY ${SOURCE_DIR}/missions DESTINATION ${WORK_DIR})
set(mdir ${WORK_DIR}/missions)

set(count 0)
set(failures "")
foreach(doc ${DOCS})
  file(STRINGS ${SOURCE_DIR}/${doc} lines)
  set(in_block FALSE)
  set(lineno 0)
  foreach(line IN LISTS lines)
    math(EXPR lineno "${lineno} + 1")
    if(NOT in_block)
      if(line MATCHES "^[ ]*```xml[ ]*$")
        set(in_block TRUE)
        set(block "")
        math(EXPR start "${lineno} + 1")
      endif()
      continue()
    endif()
    if(NOT line MATCHES "^[ ]*```[ ]*$")
      string(APPEND block "${line}\n")
      continue()
    endif()
    set(in_block FALSE)
    math(EXPR count "${count} + 1")
    string(REGEX MATCH "<([A-Za-z]+)" root "${block}")
    set(root "${CMAKE_MATCH_1}")
    if(root STREQUAL "Mission" OR block MATCHES "^[ \n]*<\\?xml")
      set(xml "${block}")
    else()
      set(targets "  <Targets><Target id=\"a\" position=\"2.0 0 1.4\" normal=\"-1 0 0\"/></Targets>\n")
      if(root STREQUAL "Targets")
        set(targets "")
      endif()
      # A declaration fragment gets a tree that visits the targets; a tree
      # fragment (a step, a Sequence...) becomes the body of ForEachTarget.
      set(body "${block}  <ForEachTarget><Hover duration_s=\"1\"/></ForEachTarget>\n")
      if(NOT root MATCHES "^(Targets|Guards|Procedure|Include|ForEachTarget)$")
        set(body "<ForEachTarget>\n${block}</ForEachTarget>\n")
      elseif(root STREQUAL "ForEachTarget")
        set(body "${block}")
      endif()
      # Targets extracted at mission start need a map to extract them from.
      set(map "")
      if(block MATCHES "<Extract[ >/]")
        set(map "  <Map component=\"octomap_ingest\" file=\"${SOURCE_DIR}/maps/plant.pcd\" resolution_m=\"0.1\"/>\n")
      endif()
      set(xml "<Mission name=\"snippet\">\n  <Platform component=\"sim\" world=\"paper_duct\"/>\n"
              "  <Controller component=\"admittance\"/>\n  <NdtSensor component=\"ut_multi_echo\"/>\n"
              "${map}${targets}${body}</Mission>\n")
      string(REPLACE ";" "" xml "${xml}")
    endif()
    string(REPLACE "/" "_" tag "${doc}")
    set(file ${mdir}/snippet_${tag}_${start}.xml)
    file(WRITE ${file} "${xml}")
    execute_process(COMMAND ${AERONDT} validate ${file} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                    ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      string(APPEND failures "\n${doc}:${start}: the <${root}> snippet does not validate:\n${err}${out}")
    else()
      message(STATUS "${doc}:${start}: <${root}> OK")
    endif()
  endforeach()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "no ```xml snippet found in ${DOCS}")
endif()
if(failures)
  message(FATAL_ERROR "${failures}")
endif()
message(STATUS "${count} XML snippet(s) validate")
