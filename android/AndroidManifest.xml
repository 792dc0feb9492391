<?xml version="1.0" encoding="utf-8"?>
<!--
  The signrt phone app. Reference manifest: android/finish-apk.sh compiles it into the APK that
  cargo-quad-apk built (whose generated manifest has no <receiver>); a test packages it with aapt
  and checks it. Keep [package.metadata.android] in android/Cargo.toml in agreement (tested).

  No network permission of any kind: messages never leave the phone.
  minSdkVersion 26 (Android 8.0): notification channels, and cargo-quad-apk dexes for API 26.
-->
<manifest xmlns:android="http://schemas.android.com/apk/res/android"
    package="org.signrt.player"
    android:versionCode="1"
    android:versionName="0.1.0">

    <uses-sdk android:minSdkVersion="26" android:targetSdkVersion="33" />

    <!-- The renderer needs OpenGL ES 2.0 (GLSL 100 shaders). -->
    <uses-feature android:glEsVersion="0x00020000" android:required="true" />
    <!-- SMS needs telephony, but the player also works on tablets without it. -->
    <uses-feature android:name="android.hardware.telephony" android:required="false" />

    <uses-permission android:name="android.permission.RECEIVE_SMS" />
    <!-- Android 13+: the "tap to sign" notification. -->
    <uses-permission android:name="android.permission.POST_NOTIFICATIONS" />

    <application
        android:label="signrt"
        android:hasCode="true"
        android:allowBackup="false"
        android:theme="@android:style/Theme.DeviceDefault.NoActionBar.Fullscreen">

        <activity
            android:name=".MainActivity"
            android:label="signrt"
            android:exported="true"
            android:launchMode="singleTask"
            android:configChanges="orientation|keyboardHidden|screenSize">
            <meta-data android:name="android.app.lib_name" android:value="player" />
            <intent-filter>
                <action android:name="android.intent.action.MAIN" />
                <category android:name="android.intent.category.LAUNCHER" />
            </intent-filter>
        </activity>

        <!-- Only the system (holder of BROADCAST_SMS) may deliver to it. -->
        <receiver
            android:name="org.signrt.sms.SmsReceiver"
            android:exported="true"
            android:permission="android.permission.BROADCAST_SMS">
            <intent-filter>
                <action android:name="android.provider.Telephony.SMS_RECEIVED" />
            </intent-filter>
        </receiver>
    </application>
</manifest>
