package org.signrt.sms;

/**
 * The Java side of the SMS bridge: plain Java (no android.* imports) so that the host tests
 * compile it with javac and call it in an OpenJDK started from Rust. The native methods are
 * the Rust functions in android/src/bridge.rs.
 *
 * Messages never leave the phone: these calls only move text from the receiver into the
 * player's queue in the same process.
 */
public final class SmsBridge {
    public static final int EMPTY = 0;
    public static final int QUEUED = 1;
    public static final int OVERFLOW = 2;
    public static final int TOO_LONG = 3;

    /** What became of one assembled message. */
    public static final class Delivery {
        public final int status;
        /** 0 for EMPTY and TOO_LONG. */
        public final long id;
        /** Null unless QUEUED or OVERFLOW. */
        public final String sender;
        public final String text;

        Delivery(int status, long id, String sender, String text) {
            this.status = status;
            this.id = id;
            this.sender = sender;
            this.text = text;
        }
    }

    private SmsBridge() {}

    /** Pairs (status, id), one pair per assembled message, in order. */
    static native long[] nativeDeliver(String[] senders, String[] bodies, long[] timestampsMs);
    static native String nativeText(long id);
    static native String nativeSender(long id);
    static native boolean nativeOpen(long id, String sender, String text);
    static native int nativePending();

    /**
     * Hand over the PDUs of one SMS_RECEIVED broadcast, in PDU order (the arrays are parallel).
     * Consecutive parts of one sender are one message.
     */
    public static Delivery[] deliver(String[] senders, String[] bodies, long[] timestampsMs) {
        long[] r = nativeDeliver(senders, bodies, timestampsMs);
        Delivery[] out = new Delivery[r.length / 2];
        for (int i = 0; i < out.length; i++) {
            int status = (int) r[2 * i];
            long id = r[2 * i + 1];
            String sender = null;
            String text = null;
            if (status == QUEUED || status == OVERFLOW) {
                sender = nativeSender(id);
                text = nativeText(id);
            }
            out[i] = new Delivery(status, id, sender, text);
        }
        return out;
    }

    /**
     * A tapped notification: sign message {@code id} at once. {@code sender} and {@code text}
     * are the notification's own copy, used if the process was restarted since.
     */
    public static boolean open(long id, String sender, String text) {
        return nativeOpen(id, sender, text);
    }

    public static int pending() {
        return nativePending();
    }
}
