// Injected into miniquad's MainActivity by cargo-quad-apk (quad.toml: main_activity_inject).
// Sections run from "//% NAME" to "//% END". Not a compilation unit on its own.

//% IMPORTS
import android.Manifest;
import android.content.IntentFilter;
import android.content.pm.PackageManager;
import org.signrt.bench.BenchBridge;
import org.signrt.sms.SignNotifier;
import org.signrt.sms.SmsBridge;
import org.signrt.sms.SmsReceiver;
//% END

//% MAIN_ACTIVITY_BODY
    private SmsReceiver signrtReceiver;

    /** A tapped notification: sign that message now (once; not again on rotation). */
    private void signrtOpen(Intent intent) {
        if (intent == null || !intent.hasExtra(SignNotifier.EXTRA_ID)) {
            return;
        }
        SmsBridge.open(intent.getLongExtra(SignNotifier.EXTRA_ID, 0),
                intent.getStringExtra(SignNotifier.EXTRA_SENDER),
                intent.getStringExtra(SignNotifier.EXTRA_TEXT));
        intent.removeExtra(SignNotifier.EXTRA_ID);
    }

    /** `am start ... --ez bench true [--ei frames N]`: run the bench mode (once per intent). */
    private void signrtBench(Intent intent) {
        if (intent == null || !intent.getBooleanExtra(BenchBridge.EXTRA_BENCH, false)) {
            return;
        }
        // The external files folder is readable with `adb pull` without root; else the private one.
        java.io.File dir = getExternalFilesDir(null);
        if (dir == null) {
            dir = getFilesDir();
        }
        BenchBridge.onIntent(true, intent.getIntExtra(BenchBridge.EXTRA_FRAMES, 0),
                dir == null ? null : dir.getAbsolutePath());
        intent.removeExtra(BenchBridge.EXTRA_BENCH);
    }

    @Override
    protected void onNewIntent(Intent intent) {
        super.onNewIntent(intent);
        setIntent(intent);
        signrtOpen(intent);
        signrtBench(intent);
    }
//% END

//% MAIN_ACTIVITY_ON_CREATE
        SignNotifier.createChannel(this);
        java.util.ArrayList<String> signrtWanted = new java.util.ArrayList<String>();
        if (checkSelfPermission(Manifest.permission.RECEIVE_SMS) != PackageManager.PERMISSION_GRANTED) {
            signrtWanted.add(Manifest.permission.RECEIVE_SMS);
        }
        if (Build.VERSION.SDK_INT >= 33
                && checkSelfPermission("android.permission.POST_NOTIFICATIONS") != PackageManager.PERMISSION_GRANTED) {
            signrtWanted.add("android.permission.POST_NOTIFICATIONS");
        }
        if (!signrtWanted.isEmpty()) {
            requestPermissions(signrtWanted.toArray(new String[0]), 7001);
        }
        if (!SmsReceiver.declaredInManifest(this)) {
            // Generated manifest without <receiver>: listen while the activity lives.
            signrtReceiver = new SmsReceiver();
            IntentFilter signrtFilter = new IntentFilter(SmsReceiver.ACTION);
            if (Build.VERSION.SDK_INT >= 33) {
                registerReceiver(signrtReceiver, signrtFilter,
                        "android.permission.BROADCAST_SMS", null, Context.RECEIVER_EXPORTED);
            } else {
                registerReceiver(signrtReceiver, signrtFilter,
                        "android.permission.BROADCAST_SMS", null);
            }
        }
        signrtOpen(getIntent());
        signrtBench(getIntent());
//% END
