"""bpy.app.handlers wiring shared by the modules that listen: (handler list, function) pairs,
added once and removed again, so that re-enabling the add-on never doubles a handler."""


def connect(pairs):
    for handlers, fn in pairs:
        if fn not in handlers:
            handlers.append(fn)


def disconnect(pairs):
    for handlers, fn in pairs:
        if fn in handlers:
            handlers.remove(fn)
