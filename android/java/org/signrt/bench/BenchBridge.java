package org.signrt.bench;

/**
 * The phone app's bench mode, Java side: the launching intent's extras are handed to Rust
 * (android/src/bridge.rs), which runs the bench at the next frame (android/src/bench.rs).
 * Plain Java (no android.* imports) so that the host tests compile it with javac and call it in
 * an OpenJDK started from Rust; MainActivityInject.java reads the extras and calls
 * {@link #onIntent}.
 *
 * <pre>
 * adb shell am start -n org.signrt.player/.MainActivity --ez bench true [--ei frames 180]
 * </pre>
 */
public final class BenchBridge {
    /** Boolean extra: run the bench. */
    public static final String EXTRA_BENCH = "bench";
    /** Int extra: frames per timed loop (0 or absent: the phone default). */
    public static final String EXTRA_FRAMES = "frames";

    private BenchBridge() {}

    /** Queue a bench: frames per loop (≤ 0: default), the folder bench.json goes to (may be null). */
    static native boolean nativeRequest(int frames, String filesDir);

    /**
     * An intent's bench extras. Returns whether a bench was requested (the stage starts it at
     * its next frame; a request that arrives while one runs waits for it to finish).
     */
    public static boolean onIntent(boolean bench, int frames, String filesDir) {
        if (!bench) {
            return false;
        }
        return nativeRequest(frames, filesDir);
    }
}
