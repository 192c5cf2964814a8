# Sourced by the live tests. live_url STDERR PID: the ws:// address a
# `hilbench run --live ...:0` printed on STDERR, once it has (up to 60 s,
# or until the bench PID has exited); empty if it never did.
live_url() {
    local url="" _
    for _ in $(seq 600); do
        url=$(grep -o 'ws://[0-9.]*:[0-9]*' "$1" | head -1)
        [[ -n $url ]] && break
        kill -0 "$2" 2>/dev/null || break
        sleep 0.1
    done
    echo "$url"
}
