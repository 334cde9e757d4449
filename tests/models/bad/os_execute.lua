model "os"
os.execute("touch /tmp/hertz_pwned")
