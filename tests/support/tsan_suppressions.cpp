// ThreadSanitizer's built-in options and suppressions for the test executables of a
// -DMOP_SANITIZE=thread build and the CLI they run (docs/reliability.md).
//  - ignore_noninstrumented_modules: LLVM's OpenMP runtime (libomp) synchronises its threads
//    in code TSan does not see; its Archer tool asks for this option so that the runtime's own
//    accesses are not reported (a race between libomp's mutex init and lock, seen here).
//    Races in mop's code inside parallel regions are still reported (checked on a racy loop).
//  - libOpenNI2 (loaded with PCL's io library) unlocks a mutex it never locked in its own
//    static initialiser, before main.
extern "C" const char* __tsan_default_options() { return "ignore_noninstrumented_modules=1"; }
extern "C" const char* __tsan_default_suppressions() { return "called_from_lib:libOpenNI2.so.0\n"; }
