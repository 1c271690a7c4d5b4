// The executable's memory allocator: jemalloc (linked into `gesturelab` only, in place of glibc's
// malloc for the whole process: our code, Mesa's llvmpipe, libx264, libav, flite), configured by
// the `malloc_conf` string that jemalloc reads when it starts (jemalloc(3), "TUNING").
//
// Why: a render touches well over 100 MB of fresh memory (llvmpipe's multisampled render targets
// and cached layers, the frame queue, x264's frame pool), and on the virtual machines GestureLab is
// developed and run on a first touch of a 4 KiB page costs 10-30 us: 4 KiB pages made a
// `gesturelab render` of a 10 s clip take some 40 000 page faults.
// "thp:always" backs jemalloc's mappings with 2 MiB transparent huge pages (madvise
// MADV_HUGEPAGE, which the kernel's default "madvise" THP mode honours), so the same memory
// arrives in far fewer faults (under 10 000 in all, and some 7-10 % less CPU time);
// "metadata_thp:always" does the same for jemalloc's own bookkeeping. Peak memory stays under the
// 300 MB target (docs/design.md "Dependencies"). Not in the sanitizer build: AddressSanitizer
// brings its own allocator.
extern "C" {
// jemalloc looks this symbol up in the executable (it must have this name and C linkage).
extern const char* const malloc_conf;
const char* const malloc_conf = "thp:always,metadata_thp:always";
}
