// SPDX-License-Identifier: Apache-2.0
// Decodes an LCM log the way lcm-spy does: the Java types are found on the class path by
// fingerprint (lcm.spy.LCMTypeDatabase, the class lcm-spy itself uses), then each event is
// decoded and its public fields printed, one event per line, for lcm_log_java_crosscheck.py.
//
// Run with the JDK's single-file launcher (no build step):
//   java -cp /usr/share/java/lcm.jar:build/release/lcmtypes/velbench_lcmtypes.jar \
//        tests/integration/LcmLogDump.java run.lcmlog [velbench.bench_state_t ...]
// The optional class names are checked first: each must be known to the type database under its
// own LCM_FINGERPRINT. Output lines:
//   type <class> <fingerprint>
//   event <n> <channel> <log utime> <class> <field>=<value> ...   (arrays as [a,b], doubles %.17g)
// Exit status 1 when a type or an event's fingerprint is unknown, or the log is unreadable.
import java.io.EOFException;
import java.lang.reflect.Array;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.ByteBuffer;
import java.util.Locale;

public class LcmLogDump {
  static String format(Object v) {
    if (v == null) return "null";
    if (v.getClass().isArray()) {
      StringBuilder b = new StringBuilder("[");
      for (int i = 0; i < Array.getLength(v); ++i) {
        if (i > 0) b.append(',');
        b.append(format(Array.get(v, i)));
      }
      return b.append(']').toString();
    }
    if (v instanceof Double || v instanceof Float) {
      return String.format(Locale.ROOT, "%.17g", ((Number) v).doubleValue());
    }
    if (v instanceof String) return "\"" + ((String) v).replace("\\", "\\\\").replace(" ", "\\s") + "\"";
    return v.toString();
  }

  public static void main(String[] args) throws Exception {
    if (args.length < 1) {
      System.err.println("usage: LcmLogDump LOG [CLASS ...]");
      System.exit(2);
    }
    lcm.spy.LCMTypeDatabase types = new lcm.spy.LCMTypeDatabase();
    int failures = 0;
    for (int i = 1; i < args.length; ++i) {
      Class<?> cls = Class.forName(args[i]);
      long fingerprint = cls.getField("LCM_FINGERPRINT").getLong(null);
      Class<?> found = types.getClassByFingerprint(fingerprint);
      if (found != cls) {
        System.err.printf("FAIL: %s (fingerprint %016x) is not in lcm-spy's type database%n", args[i], fingerprint);
        ++failures;
      }
      System.out.printf("type %s %016x%n", args[i], fingerprint);
    }

    lcm.logging.Log log = new lcm.logging.Log(args[0], "r");
    StringBuilder line = new StringBuilder();
    while (true) {
      lcm.logging.Log.Event ev;
      try {
        ev = log.readNext();
      } catch (EOFException end) {
        break;
      }
      long fingerprint = ByteBuffer.wrap(ev.data, 0, 8).getLong();
      Class<?> cls = types.getClassByFingerprint(fingerprint);
      if (cls == null) {
        System.err.printf("FAIL: event %d on %s: unknown fingerprint %016x%n", ev.eventNumber, ev.channel, fingerprint);
        ++failures;
        continue;
      }
      Object msg = cls.getConstructor(byte[].class).newInstance((Object) ev.data);
      line.setLength(0);
      line.append("event ").append(ev.eventNumber).append(' ').append(ev.channel).append(' ').append(ev.utime)
          .append(' ').append(cls.getName());
      for (Field f : cls.getFields()) {
        if (Modifier.isStatic(f.getModifiers())) continue;
        line.append(' ').append(f.getName()).append('=').append(format(f.get(msg)));
      }
      System.out.println(line);
    }
    log.close();
    System.exit(failures == 0 ? 0 : 1);
  }
}
