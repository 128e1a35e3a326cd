"""`mdao fly`: a vehicle flown in real time from a local web page (session.py: the live flight, levers
and recording; server.py: the standard-library HTTP server; page.html: the cockpit)."""
