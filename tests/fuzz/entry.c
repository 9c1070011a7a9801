/* entry.c -- names the function a harness binary fuzzes (fuzz_ade.c): built with -DFUZZ_FUNCTION=<name>. */
#define FZ_STR2(x) #x
#define FZ_STR(x) FZ_STR2(x)

extern const char fuzz_function[];
const char fuzz_function[] = FZ_STR(FUZZ_FUNCTION);
