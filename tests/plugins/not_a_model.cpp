// A shared library that is not an attain model (no ATTAIN_MODEL): refused at load.
extern "C" int answer() { return 42; }
