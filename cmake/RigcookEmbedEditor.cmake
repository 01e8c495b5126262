# Writes OUT, a header holding the landmark editor's page (HTML) and script
# (SCRIPT) as raw string literals, so that the executable serves them itself.
#   cmake -DHTML=index.html -DSCRIPT=editor.js -DOUT=editor_page.h -P RigcookEmbedEditor.cmake
file(READ "${HTML}" html)
file(READ "${SCRIPT}" script)
foreach(text html script)
  string(FIND "${${text}}" ")rigcook_editor\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${text} holds the raw string's closing delimiter")
  endif()
endforeach()
file(WRITE "${OUT}.tmp" "// Generated from importer/cli/editor by cmake/RigcookEmbedEditor.cmake.\n#pragma once\n\n"
  "inline constexpr const char kEditorIndexHtml[] = R\"rigcook_editor(${html})rigcook_editor\";\n\n"
  "inline constexpr const char kEditorScript[] = R\"rigcook_editor(${script})rigcook_editor\";\n")
file(RENAME "${OUT}.tmp" "${OUT}")
