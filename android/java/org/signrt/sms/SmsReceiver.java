package org.signrt.sms;

import android.content.BroadcastReceiver;
import android.content.Context;
import android.content.Intent;
import android.content.pm.ResolveInfo;
import android.provider.Telephony;
import android.telephony.SmsMessage;
import android.util.Log;

import java.util.List;

/**
 * SMS_RECEIVED → the player's queue (through {@link SmsBridge}, in this process) → a
 * notification that opens the player on the message. Nothing is sent anywhere.
 *
 * Declared in android/AndroidManifest.xml (works with no activity running: Android starts the
 * process for it). With cargo-quad-apk's generated manifest, which has no receiver, the
 * activity registers one while it lives instead (see MainActivityInject.java).
 */
public class SmsReceiver extends BroadcastReceiver {
    public static final String ACTION = "android.provider.Telephony.SMS_RECEIVED";
    /** The Rust library: cargo-quad-apk names it after the binary, "player". */
    static final String LIBRARY = "player";
    private static boolean loaded;

    static synchronized boolean ensureNative() {
        if (!loaded) {
            try {
                System.loadLibrary(LIBRARY);
                loaded = true;
            } catch (UnsatisfiedLinkError e) {
                Log.e("signrt", "cannot load lib" + LIBRARY + ".so: " + e);
            }
        }
        return loaded;
    }

    /** Whether the installed manifest declares this receiver (else the activity registers it). */
    public static boolean declaredInManifest(Context ctx) {
        Intent probe = new Intent(ACTION).setPackage(ctx.getPackageName());
        List<ResolveInfo> found = ctx.getPackageManager().queryBroadcastReceivers(probe, 0);
        return found != null && !found.isEmpty();
    }

    @Override
    public void onReceive(Context ctx, Intent intent) {
        if (intent == null || !ACTION.equals(intent.getAction())) {
            return;
        }
        SmsMessage[] msgs = Telephony.Sms.Intents.getMessagesFromIntent(intent);
        if (msgs == null || msgs.length == 0) {
            return;
        }
        String[] senders = new String[msgs.length];
        String[] bodies = new String[msgs.length];
        long[] stamps = new long[msgs.length];
        for (int i = 0; i < msgs.length; i++) {
            SmsMessage m = msgs[i];
            String from = m == null ? null : m.getDisplayOriginatingAddress();
            String body = m == null ? null : m.getDisplayMessageBody();
            senders[i] = from == null ? "" : from;
            bodies[i] = body == null ? "" : body;
            stamps[i] = m == null ? 0 : m.getTimestampMillis();
        }
        if (!ensureNative()) {
            return;
        }
        SmsBridge.Delivery[] ds;
        try {
            ds = SmsBridge.deliver(senders, bodies, stamps);
        } catch (IllegalArgumentException e) {
            Log.e("signrt", "SMS not queued: " + e.getMessage());
            return;
        }
        for (SmsBridge.Delivery d : ds) {
            SignNotifier.post(ctx, d);
        }
    }
}
