// Decodes dlc traffic the way lcm-spy does: lcm.spy.LCMTypeDatabase finds the generated classes
// on the class path by fingerprint, and each message is built with the class's DataInput
// constructor. Checks, for every dlc channel of `axes` axes, that a message arrived, that its
// fingerprint names the channel's type, and that its fields hold what lcm_probe publishes
// (see SampleValues in lcm_probe.cc).
// With a screenshot path (and a display) it also starts lcm-spy itself (lcm.spy.Spy from
// lcm.jar) in this JVM, and once the traffic is in, reads lcm-spy's own channel table: every dlc
// channel's row must name its type and count no undecodable message. Then it saves a
// screenshot of the display.
//
//   java -cp lcm.jar:jchart2d.jar:lcmtypes.jar:. LcmJarCheck URL AXES TIMEOUT_S [SCREENSHOT.png]
// Exit 0: every channel decoded and checked. Exit 1: lists what is missing or wrong.
import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.io.ByteArrayInputStream;
import java.io.DataInputStream;
import java.io.DataInput;
import java.io.File;
import java.lang.reflect.Field;
import java.util.Arrays;
import java.util.Map;
import java.util.TreeMap;

public class LcmJarCheck implements lcm.lcm.LCMSubscriber {
  private final lcm.spy.LCMTypeDatabase types = new lcm.spy.LCMTypeDatabase();
  private final Map<String, String> expectedType = new TreeMap<>();
  private final Map<String, String> verdict = new TreeMap<>();  // channel -> "ok" or a problem

  LcmJarCheck(int axes) {
    expectedType.put("DLC_REPETITION", "dlc.repetition_t");
    expectedType.put("PLANT_STATUS", "dlc.plant_status_t");
    for (int i = 0; i < axes; ++i) {
      expectedType.put("AXIS" + i + "_OUTPUT", "dlc.axis_output_t");
      expectedType.put("AXIS" + i + "_INPUT", "dlc.axis_input_t");
      expectedType.put("AXIS" + i + "_REPORT", "dlc.axis_report_t");
      expectedType.put("AXIS" + i + "_TABLE", "dlc.axis_table_t");
      expectedType.put("AXIS" + i + "_HISTORY", "dlc.axis_history_t");
    }
  }

  synchronized boolean done() {
    for (String channel : expectedType.keySet()) {
      if (!"ok".equals(verdict.get(channel))) return false;
    }
    return true;
  }

  @Override
  public synchronized void messageReceived(lcm.lcm.LCM lcm, String channel, lcm.lcm.LCMDataInputStream ins) {
    if (!expectedType.containsKey(channel) || "ok".equals(verdict.get(channel))) return;
    try {
      byte[] data = new byte[ins.available()];
      ins.readFully(data);
      long fingerprint = new DataInputStream(new ByteArrayInputStream(data)).readLong();
      Class<?> cls = types.getClassByFingerprint(fingerprint);
      if (cls == null) {
        verdict.put(channel, "fingerprint " + Long.toHexString(fingerprint) + " is in no class on the class path");
        return;
      }
      if (!cls.getName().equals(expectedType.get(channel))) {
        verdict.put(channel, "decoded as " + cls.getName() + ", expected " + expectedType.get(channel));
        return;
      }
      Object msg = cls.getConstructor(DataInput.class)
          .newInstance(new DataInputStream(new ByteArrayInputStream(data)));
      String problem = checkValues(channel, msg);
      verdict.put(channel, problem == null ? "ok" : problem);
      if (problem == null) System.out.println("decoded " + channel + " as " + cls.getName());
    } catch (Exception e) {
      verdict.put(channel, "decode failed: " + e);
    }
  }

  private static Object get(Object msg, String field) throws Exception {
    Field f = msg.getClass().getField(field);
    return f.get(msg);
  }

  private static String expect(Object msg, String field, Object value) throws Exception {
    Object actual = get(msg, field);
    boolean same = (actual instanceof double[]) ? Arrays.equals((double[]) actual, (double[]) value)
                 : (actual instanceof byte[]) ? Arrays.equals((byte[]) actual, (byte[]) value)
                 : (actual instanceof int[]) ? Arrays.equals((int[]) actual, (int[]) value)
                 : (actual instanceof long[]) ? Arrays.equals((long[]) actual, (long[]) value)
                 : actual.equals(value);
    if (same) return null;
    return field + " = " + shown(actual) + ", expected " + shown(value);
  }

  private static String shown(Object value) {
    if (value instanceof double[]) return Arrays.toString((double[]) value);
    if (value instanceof byte[]) return Arrays.toString((byte[]) value);
    if (value instanceof int[]) return Arrays.toString((int[]) value);
    if (value instanceof long[]) return Arrays.toString((long[]) value);
    return String.valueOf(value);
  }

  // The values lcm_probe publishes (SampleValues); null when all match.
  private static String checkValues(String channel, Object msg) throws Exception {
    int rep = (Integer) get(msg, "rep");
    if (rep < 1) return "rep = " + rep + ", expected >= 1";
    Object[][] fields;
    int axis = channel.startsWith("AXIS") ? Integer.parseInt(channel.substring(4, channel.indexOf('_'))) : 0;
    if (channel.equals("DLC_REPETITION")) {
      fields = new Object[][] {{"session", 4242L}, {"steps", 100}, {"sample_time", 0.01},
                               {"mode", (byte) 1}, {"phase", (byte) 1}};
    } else if (channel.equals("PLANT_STATUS")) {
      fields = new Object[][] {{"session", 4242L}, {"step", 7}, {"state", (byte) 1},
                               {"ignored_messages", 3L}, {"retransmissions", 5L},
                               {"num_axes", 2}, {"misses", new int[] {4, 0}},
                               {"applied_digest", new long[] {11L, -12L}},
                               {"total_misses", 9L}, {"lateness_p99", 2.5e-5}, {"overruns", 1L}};
    } else if (channel.endsWith("_TABLE")) {
      fields = new Object[][] {{"session", 4242L}, {"num_inputs", 2},
                               {"input", new double[] {0.5 + axis, -0.5}}};
    } else if (channel.endsWith("_HISTORY")) {
      fields = new Object[][] {{"session", 4242L}, {"num_samples", 3},
                               {"position", new double[] {0, 0.25 + axis, 0.75}},
                               {"velocity", new double[] {0, 1, 2}}, {"num_inputs", 2},
                               {"input", new double[] {axis, axis}},
                               {"held", new byte[] {0, 1}}};
    } else if (channel.endsWith("_OUTPUT")) {
      fields = new Object[][] {{"session", 4242L}, {"step", 10 + axis}, {"position", 0.5 + axis},
                               {"velocity", -0.25}, {"nonce", 30L + axis}};
    } else if (channel.endsWith("_INPUT")) {
      fields = new Object[][] {{"session", 4242L}, {"step", 20 + axis}, {"u", 1.5 + axis},
                               {"restart", (byte) 0}, {"answers", 30L + axis}};
    } else {
      fields = new Object[][] {{"session", 4242L}, {"axis", axis}, {"max_abs_error", 0.25},
                               {"rms_error", 0.125}, {"num_samples", 3},
                               {"desired", new double[] {0, 0.5, 1}},
                               {"output", new double[] {0, 0.25, 0.75}}, {"num_inputs", 2},
                               {"input", new double[] {axis, -(double) axis}},
                               {"held", new byte[] {0, 1}}};
    }
    for (Object[] f : fields) {
      String problem = expect(msg, (String) f[0], f[1]);
      if (problem != null) return problem;
    }
    return null;
  }

  private static javax.swing.JTable findTable(Component c) {
    if (c instanceof javax.swing.JTable) return (javax.swing.JTable) c;
    if (c instanceof Container) {
      for (Component child : ((Container) c).getComponents()) {
        javax.swing.JTable t = findTable(child);
        if (t != null) return t;
      }
    }
    return null;
  }

  private static int column(javax.swing.table.TableModel model, String name) {
    for (int c = 0; c < model.getColumnCount(); ++c) {
      if (model.getColumnName(c).equals(name)) return c;
    }
    throw new IllegalStateException("lcm-spy's table has no column '" + name + "'");
  }

  // Reads lcm-spy's channel table: channel -> problem, or "ok" when its row names the expected
  // type and counts no undecodable message.
  private Map<String, String> spyVerdicts() throws Exception {
    final Map<String, String> result = new TreeMap<>();
    javax.swing.SwingUtilities.invokeAndWait(() -> {
      javax.swing.JTable table = null;
      for (Frame f : Frame.getFrames()) {
        if (table == null && f.getTitle().equals("LCM Spy")) table = findTable(f);
      }
      for (String channel : expectedType.keySet()) result.put(channel, "no row in lcm-spy's table");
      if (table == null) return;
      javax.swing.table.TableModel model = table.getModel();
      int channelCol = column(model, "Channel");
      int typeCol = column(model, "Type");
      int badCol = column(model, "Undecodable");
      for (int r = 0; r < model.getRowCount(); ++r) {
        String channel = String.valueOf(model.getValueAt(r, channelCol));
        if (!expectedType.containsKey(channel)) continue;
        String type = String.valueOf(model.getValueAt(r, typeCol));
        String bad = String.valueOf(model.getValueAt(r, badCol)).trim();
        String want = expectedType.get(channel);
        if (!want.equals(type) && !want.endsWith("." + type)) {
          result.put(channel, "lcm-spy shows type '" + type + "', expected " + want);
        } else if (!bad.equals("0")) {
          result.put(channel, "lcm-spy counts " + bad + " undecodable messages");
        } else {
          result.put(channel, "ok");
          System.out.println("lcm-spy table: " + channel + " is " + type + ", 0 undecodable");
        }
      }
    });
    return result;
  }

  public static void main(String[] args) throws Exception {
    if (args.length < 3) {
      System.err.println("usage: LcmJarCheck URL AXES TIMEOUT_S [SCREENSHOT.png]");
      System.exit(2);
    }
    LcmJarCheck check = new LcmJarCheck(Integer.parseInt(args[1]));
    boolean withSpy = args.length >= 4;
    if (withSpy) lcm.spy.Spy.main(new String[] {"--lcm-url=" + args[0]});
    lcm.lcm.LCM lcm = new lcm.lcm.LCM(args[0]);
    lcm.subscribeAll(check);
    System.out.println("ready");
    long deadline = System.currentTimeMillis() + 1000L * Integer.parseInt(args[2]);
    while (!check.done() && System.currentTimeMillis() < deadline) Thread.sleep(20);
    if (args.length >= 4) {
      Thread.sleep(1500);  // let lcm-spy's table repaint with the traffic before the picture
      java.awt.Rectangle screen = new java.awt.Rectangle(java.awt.Toolkit.getDefaultToolkit().getScreenSize());
      java.awt.image.BufferedImage shot = new java.awt.Robot().createScreenCapture(screen);
      javax.imageio.ImageIO.write(shot, "png", new File(args[3]));
      System.out.println("screenshot " + args[3]);
    }
    boolean ok = true;
    if (withSpy) {
      for (Map.Entry<String, String> e : check.spyVerdicts().entrySet()) {
        if (!e.getValue().equals("ok")) {
          System.out.println("FAIL lcm-spy " + e.getKey() + ": " + e.getValue());
          ok = false;
        }
      }
    }
    synchronized (check) {
      for (String channel : check.expectedType.keySet()) {
        String v = check.verdict.getOrDefault(channel, "no message arrived");
        if (!v.equals("ok")) {
          System.out.println("FAIL " + channel + ": " + v);
          ok = false;
        }
      }
    }
    System.exit(ok ? 0 : 1);  // (no lcm.close(): its receive thread would print "Socket closed")
  }
}
