package org.signrt.sms;

import android.app.Notification;
import android.app.NotificationChannel;
import android.app.NotificationManager;
import android.app.PendingIntent;
import android.content.Context;
import android.content.Intent;

/** The "tap to sign" notification; tapping opens the player on that message. */
public final class SignNotifier {
    public static final String CHANNEL = "signrt-sms";
    public static final String EXTRA_ID = "org.signrt.sms.ID";
    public static final String EXTRA_SENDER = "org.signrt.sms.SENDER";
    public static final String EXTRA_TEXT = "org.signrt.sms.TEXT";

    private SignNotifier() {}

    public static void createChannel(Context ctx) {
        NotificationManager nm = ctx.getSystemService(NotificationManager.class);
        if (nm == null) {
            return;
        }
        NotificationChannel ch = new NotificationChannel(
                CHANNEL, "Messages to sign", NotificationManager.IMPORTANCE_HIGH);
        ch.setLockscreenVisibility(Notification.VISIBILITY_PRIVATE);
        nm.createNotificationChannel(ch);
    }

    public static void post(Context ctx, SmsBridge.Delivery d) {
        if (d.status != SmsBridge.QUEUED && d.status != SmsBridge.OVERFLOW) {
            return;
        }
        NotificationManager nm = ctx.getSystemService(NotificationManager.class);
        Intent open = ctx.getPackageManager().getLaunchIntentForPackage(ctx.getPackageName());
        if (nm == null || open == null) {
            return;
        }
        createChannel(ctx);
        open.addFlags(Intent.FLAG_ACTIVITY_NEW_TASK | Intent.FLAG_ACTIVITY_SINGLE_TOP);
        open.putExtra(EXTRA_ID, d.id);
        open.putExtra(EXTRA_SENDER, d.sender);
        open.putExtra(EXTRA_TEXT, d.text);
        PendingIntent pi = PendingIntent.getActivity(ctx, (int) d.id, open,
                PendingIntent.FLAG_IMMUTABLE | PendingIntent.FLAG_UPDATE_CURRENT);
        String title = d.status == SmsBridge.OVERFLOW
                ? "Sign queue full: tap to sign this now"
                : "Tap to see this message signed";
        Notification n = new Notification.Builder(ctx, CHANNEL)
                .setSmallIcon(android.R.drawable.sym_action_chat)
                .setContentTitle(title)
                .setContentText(d.sender + ": " + d.text)
                .setStyle(new Notification.BigTextStyle().bigText(d.text))
                .setCategory(Notification.CATEGORY_MESSAGE)
                .setVisibility(Notification.VISIBILITY_PRIVATE)
                .setContentIntent(pi)
                .setAutoCancel(true)
                .build();
        nm.notify((int) d.id, n);
    }
}
