// rigcook_assimp_import FILE MAX_INPUT_BYTES: the Assimp reader's import, run
// in a process of its own by the plugin (see isolated_import.h).
#include "import_assimp.h"
#include "rigcook/sanitizers.h"

#ifdef RIGCOOK_ASAN
// Assimp leaks on many of the files it refuses; in sanitizer builds (the
// fuzzer's) the helper's leak report would turn its result into a failure.
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

int main(int argc, char** argv) { return rigcook::assimp::ImportHelperMain(argc, argv); }
