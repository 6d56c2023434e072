<?xml version="1.0" encoding="UTF-8"?>
<AdapterType Name="DYN_LINK" Comment="Recursive Newton-Euler between neighbouring joints: plug on the base side, socket on the tip side">
	<Identification Standard="61499-1"/>
	<VersionInfo Organization="jointblocks" Version="1.0" Author="jointblocks" Date="2026-12-14"/>
	<InterfaceList>
		<EventInputs>
			<Event Name="BWD" Type="Event" Comment="backward recursion: the wrench link i+1 takes from link i, in F_i about its origin">
				<With Var="F"/>
				<With Var="N"/>
			</Event>
		</EventInputs>
		<EventOutputs>
			<Event Name="FWD" Type="Event" Comment="forward recursion: the motion of F_i">
				<With Var="W"/>
				<With Var="DW"/>
				<With Var="DV"/>
			</Event>
		</EventOutputs>
		<InputVars>
			<VarDeclaration Name="F" Type="VEC3" Comment="force, N"/>
			<VarDeclaration Name="N" Type="VEC3" Comment="moment about the origin, N m"/>
		</InputVars>
		<OutputVars>
			<VarDeclaration Name="W" Type="VEC3" Comment="angular velocity, rad/s"/>
			<VarDeclaration Name="DW" Type="VEC3" Comment="angular acceleration, rad/s2"/>
			<VarDeclaration Name="DV" Type="VEC3" Comment="linear acceleration of the origin, gravity included, m/s2"/>
		</OutputVars>
	</InterfaceList>
</AdapterType>
