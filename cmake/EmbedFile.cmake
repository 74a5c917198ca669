# fabric_embed_text(TARGET_VAR OUT_CC NAMESPACE SYMBOL FILE): compiles a text file into the binary
# as `std::string_view NAMESPACE::SYMBOL()`, so installed programs need no data files beside them.
function(fabric_embed_text out_cc namespace symbol file)
  add_custom_command(
    OUTPUT ${out_cc}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out_cc} -DNS=${namespace} -DSYM=${symbol}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding ${file}")
endfunction()
