// fontconfig (used by cairo's toy text API) keeps its font cache until exit on purpose;
// LeakSanitizer reports it as a leak. Ours are still reported.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}
