# The MAVLink 2 C headers of the ardupilotmega dialect (which includes common), generated at
# build time by pymavlink's mavgen from the definitions its wheel ships (scripts/install_deps
# installs the pinned release), so that the messages are the official ones and nothing
# generated is in git. Used by the package and by the fuzz project (test/fuzz), each into its
# own build tree.
#
#   generate_mavlink_headers(TARGET OUT_DIR)
# adds the custom target TARGET that writes OUT_DIR/mavlink_c/{ardupilotmega,common}/mavlink.h;
# OUT_DIR is the include directory. Configuration stops when pymavlink is missing.
function(generate_mavlink_headers target out_dir)
  execute_process(
    COMMAND /usr/bin/python3 -c "import os, pymavlink; print(os.path.dirname(pymavlink.__file__))"
    OUTPUT_VARIABLE pymavlink_dir OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE pymavlink_rc ERROR_QUIET)
  set(xml ${pymavlink_dir}/dialects/v20/ardupilotmega.xml)
  if(NOT pymavlink_rc EQUAL 0 OR NOT EXISTS "${xml}")
    message(FATAL_ERROR "pymavlink not found for /usr/bin/python3 (needed to generate the "
      "MAVLink headers): run scripts/install_deps (make deps)")
  endif()
  add_custom_command(
    OUTPUT ${out_dir}/mavlink_c/ardupilotmega/mavlink.h ${out_dir}/mavlink_c/common/mavlink.h
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${out_dir}/mavlink_c
    COMMAND /usr/bin/python3 -m pymavlink.tools.mavgen --lang=C --wire-protocol=2.0
      --output=${out_dir}/mavlink_c ${xml}
    DEPENDS ${xml} ${pymavlink_dir}/dialects/v20/common.xml
    COMMENT "Generating the MAVLink 2 C headers (common, ardupilotmega) with mavgen"
    VERBATIM)
  add_custom_target(${target} DEPENDS ${out_dir}/mavlink_c/ardupilotmega/mavlink.h)
endfunction()
