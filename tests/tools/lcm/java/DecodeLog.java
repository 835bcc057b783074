// Decodes every event of an LCM log through the Java classes lcm-spy would use: the types
// found on the class path by lcm-spy's own LCMTypeDatabase (by fingerprint, as lcm-spy
// finds them), each message built by its class from the logged bytes and encoded again,
// which must give the same bytes. Prints one line per event:
//   CHANNEL TYPE ok FIELD=VALUE ...     (the first scalar fields, for the test to check)
// and "decoded N of M" at the end. Exit status 1 if any event fails. Headless: no window.
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.io.EOFException;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.ByteBuffer;
import java.util.Arrays;

import lcm.lcm.LCMEncodable;
import lcm.logging.Log;
import lcm.spy.LCMTypeDatabase;

public class DecodeLog {
  public static void main(String[] args) throws Exception {
    Log log = new Log(args[0], "r");
    LCMTypeDatabase types = new LCMTypeDatabase();
    int events = 0;
    int decoded = 0;
    while (true) {
      Log.Event e;
      try {
        e = log.readNext();
      } catch (EOFException end) {
        break;
      }
      ++events;
      if (e.data.length < 8) {
        System.out.println(e.channel + " ? too short");
        continue;
      }
      long fingerprint = ByteBuffer.wrap(e.data, 0, 8).getLong();
      Class<?> cls = types.getClassByFingerprint(fingerprint);
      if (cls == null) {
        System.out.printf("%s ? no class for fingerprint %016x%n", e.channel, fingerprint);
        continue;
      }
      try {
        Object message = cls.getConstructor(byte[].class).newInstance((Object) e.data);
        ByteArrayOutputStream bytes = new ByteArrayOutputStream();
        ((LCMEncodable) message).encode(new DataOutputStream(bytes));
        if (!Arrays.equals(bytes.toByteArray(), e.data)) {
          System.out.println(e.channel + " " + cls.getName() + " re-encoded differently");
          continue;
        }
        StringBuilder line = new StringBuilder(e.channel + " " + cls.getName() + " ok");
        int shown = 0;
        for (Field f : cls.getFields()) {
          if (Modifier.isStatic(f.getModifiers()) || f.getType().isArray() || shown >= 4) continue;
          line.append(' ').append(f.getName()).append('=').append(f.get(message));
          ++shown;
        }
        System.out.println(line);
        ++decoded;
      } catch (ReflectiveOperationException | RuntimeException ex) {
        System.out.println(e.channel + " " + cls.getName() + " failed: " + ex);
      }
    }
    System.out.println("decoded " + decoded + " of " + events);
    System.exit(decoded == events && events > 0 ? 0 : 1);
  }
}
